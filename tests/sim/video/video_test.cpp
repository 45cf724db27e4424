#include "sim/video/video.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/testing/scratch_dir.hpp"

#include "scenarios/episode.hpp"
#include "sim/loop.hpp"
#include "core/units.hpp"

#include <unistd.h>

namespace asaa::sim {
namespace {

using ::testing::HasSubstr;

using ::asaa::core::kPi;

// a top-down camera 10 m above the origin: world +x right, +y up in the image
ViewCamera TopDown(int w = 320, int h = 240) {
  return LookAtCamera(Eigen::Vector3d(0.0, 0.0, 10.0), Eigen::Vector3d::Zero(),
                      Eigen::Vector3d::UnitY(), w, h, core::DegToRad(60.0));
}

// the point of the plane z = z_W that pixel (col, row) sees (pixel centre)
Eigen::Vector3d OnPlane(const ViewCamera& v, int col, int row, double z_W) {
  const Eigen::Vector3d d_C(1.0, -(col + 0.5 - v.K.cx) / v.K.fx, -(row + 0.5 - v.K.cy) / v.K.fy);
  const Eigen::Vector3d d_W = v.T_WC.linear() * d_C;
  const Eigen::Vector3d o = v.T_WC.translation();
  return o + d_W * ((z_W - o.z()) / d_W.z());
}

bool Near(const cv::Vec3b& px, const cv::Scalar& c, int tol) {
  return std::abs(px[0] - c[0]) + std::abs(px[1] - c[1]) + std::abs(px[2] - c[2]) <= tol;
}

// stdout of a shell command (ffprobe), without the trailing newline
std::string Output(const std::string& cmd) {
  std::string out;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) return out;
  char buf[512];
  size_t k = 0;
  while ((k = std::fread(buf, 1, sizeof(buf), p)) > 0) out.append(buf, k);
  ::pclose(p);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

// "codec,width,height,frames" of the first video stream, as ffprobe decodes it
std::string ProbeVideo(const std::string& path) {
  return Output("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                "stream=codec_name,width,height,nb_read_frames -of csv=p=0 '" +
                path + "'");
}

OverlayState RobotAt(const Eigen::Vector3d& p, double head_yaw) {
  OverlayState s;
  s.p_WB = p;
  s.p_WC = p;
  s.head_yaw_W_rad = head_yaw;
  s.hfov_rad = core::DegToRad(80.0);
  s.fov_length_m = 2.0;
  return s;
}

TEST(ViewCameraTest, LookAtTopDownMapsWorldAxesToImageAxes) {
  const ViewCamera v = TopDown();
  Eigen::Vector2d o, x, y;
  ASSERT_TRUE(v.Project(Eigen::Vector3d::Zero(), &o));
  ASSERT_TRUE(v.Project(Eigen::Vector3d::UnitX(), &x));
  ASSERT_TRUE(v.Project(Eigen::Vector3d::UnitY(), &y));
  EXPECT_NEAR(o.x(), 160.0, 1e-9);
  EXPECT_NEAR(o.y(), 120.0, 1e-9);
  EXPECT_GT(x.x(), o.x() + 10.0);  // +x to the right
  EXPECT_NEAR(x.y(), o.y(), 1e-9);
  EXPECT_LT(y.y(), o.y() - 10.0);  // +y up
  EXPECT_NEAR(y.x(), o.x(), 1e-9);
  EXPECT_FALSE(v.Project(Eigen::Vector3d(0.0, 0.0, 12.0), &o));  // behind
}

// the FOV wedge lies in the direction of the head yaw, within the FOV
TEST(OverlayTest, FovWedgePixelsLieAlongTheHeadYaw) {
  const ViewCamera v = TopDown();
  for (double yaw : {0.0, 1.0, 2.5, -2.0, kPi / 2.0}) {
    const OverlayState s = RobotAt(Eigen::Vector3d(0.0, 0.0, 1.0), yaw);
    cv::Mat img(240, 320, CV_8UC3, cv::Scalar(0, 0, 0));
    DrawWorldOverlays(s, v, &img);
    Eigen::Vector2d c;
    ASSERT_TRUE(v.Project(s.p_WC, &c));
    int wedge = 0;
    double sx = 0.0, sy = 0.0;
    for (int r = 0; r < img.rows; ++r) {
      for (int col = 0; col < img.cols; ++col) {
        const cv::Vec3b px = img.at<cv::Vec3b>(r, col);
        if (px[0] == 0 && px[1] == 0 && px[2] == 0) continue;
        const double du = col + 0.5 - c.x(), dv = -(r + 0.5 - c.y());  // image up = +y
        const double rho = std::hypot(du, dv);
        if (rho < 16.0) continue;  // the robot marker
        ++wedge;
        sx += du;
        sy += dv;
        // within half the FOV of the head yaw (plus antialiasing at the edges)
        const double off = std::remainder(std::atan2(dv, du) - yaw, 2.0 * kPi);
        EXPECT_LE(std::abs(off), 0.5 * s.hfov_rad + 0.15)
            << "yaw " << yaw << " at " << col << "," << r;
        EXPECT_GT(du * std::cos(yaw) + dv * std::sin(yaw), 0.0) << "yaw " << yaw;
      }
    }
    EXPECT_GT(wedge, 800) << "yaw " << yaw;
    EXPECT_NEAR(std::remainder(std::atan2(sy, sx) - yaw, 2.0 * kPi), 0.0, 0.05) << "yaw " << yaw;
  }
}

// a tracked pedestrian's 2-sigma ellipse is drawn around its predicted centre
TEST(OverlayTest, TrackEllipseIsDrawnAroundThePredictedCentre) {
  const ViewCamera v = TopDown(640, 480);
  OverlayState s = RobotAt(Eigen::Vector3d(-3.5, -2.5, 1.0), kPi);  // wedge points away
  OverlayTrack tr;
  tr.p_now_W = Eigen::Vector3d(1.0, 0.5, 0.9);
  tr.p_next_W = Eigen::Vector3d(1.6, 0.5, 0.9);
  const double a = 0.5;  // major axis direction (rad)
  const Eigen::Matrix2d R = Eigen::Rotation2Dd(a).toRotationMatrix();
  tr.cov_now = R * Eigen::Vector2d(0.3 * 0.3, 0.15 * 0.15).asDiagonal() * R.transpose();
  tr.cov_next = 4.0 * tr.cov_now;
  tr.radius_m = 0.25;
  tr.ground_z_m = 0.0;
  s.tracks.push_back(tr);
  cv::Mat img(480, 640, CV_8UC3, cv::Scalar(0, 0, 0));
  DrawWorldOverlays(s, v, &img);

  const Eigen::Matrix2d inv = tr.cov_now.inverse();
  int on_ring = 0, far = 0;
  double min_m = 1e9, max_m = 0.0;
  for (int r = 0; r < img.rows; ++r) {
    for (int c = 0; c < img.cols; ++c) {
      if (!Near(img.at<cv::Vec3b>(r, c), OverlayColors::EllipseNow(), 30)) continue;
      const Eigen::Vector2d d = OnPlane(v, c, r, 0.0).head<2>() - tr.p_now_W.head<2>();
      const double m = std::sqrt(d.dot(inv * d));  // Mahalanobis radius
      min_m = std::min(min_m, m);
      max_m = std::max(max_m, m);
      if (m > 1.6 && m < 2.4)
        ++on_ring;
      else
        ++far;
    }
  }
  EXPECT_GT(on_ring, 100);
  EXPECT_EQ(far, 0) << "Mahalanobis radii of ellipse pixels in [" << min_m << ", " << max_m << "]";
}

TEST(OverlayTest, FadedTracksAreNotDrawnInTheEllipseColour) {
  const ViewCamera v = TopDown();
  OverlayState s = RobotAt(Eigen::Vector3d(-3.5, -2.5, 1.0), kPi);
  OverlayTrack tr;
  tr.p_now_W = tr.p_next_W = Eigen::Vector3d(1.0, 0.5, 0.9);
  tr.faded = true;
  s.tracks.push_back(tr);
  cv::Mat img(240, 320, CV_8UC3, cv::Scalar(0, 0, 0));
  DrawWorldOverlays(s, v, &img);
  int coloured = 0, drawn = 0;
  for (int r = 0; r < img.rows; ++r) {
    for (int c = 0; c < img.cols; ++c) {
      const cv::Vec3b px = img.at<cv::Vec3b>(r, c);
      if (Near(px, OverlayColors::EllipseNow(), 60)) ++coloured;
      Eigen::Vector2d uv;
      ASSERT_TRUE(v.Project(tr.p_now_W, &uv));
      if (px != cv::Vec3b(0, 0, 0) && std::hypot(c - uv.x(), r - uv.y()) < 30.0) ++drawn;
    }
  }
  EXPECT_EQ(coloured, 0);
  EXPECT_GT(drawn, 20);  // but drawn, faintly
}

// SUD sectors: value 0 red, value 1 green, in the sector's direction
TEST(OverlayTest, SudRingSectorsAreColouredByValueInTheirDirection) {
  const ViewCamera v = TopDown(640, 480);
  OverlayState s = RobotAt(Eigen::Vector3d(0.0, 0.0, 1.0), 0.0);
  s.fov_length_m = 0.01;
  const int n = 8;
  for (int i = 0; i < n; ++i) {
    s.sud_dirs_rad.push_back(2.0 * kPi * i / n);
    s.sud_values.push_back(i == 2 ? 1.0 : 0.0);  // +y is fresh
  }
  s.sud_step_rad = 2.0 * kPi / n;
  cv::Mat img(480, 640, CV_8UC3, cv::Scalar(0, 0, 0));
  DrawWorldOverlays(s, v, &img);
  Eigen::Vector2d up, left;
  ASSERT_TRUE(v.Project(Eigen::Vector3d(0.0, 0.68, 1.0), &up));
  ASSERT_TRUE(v.Project(Eigen::Vector3d(-0.68, 0.0, 1.0), &left));
  const cv::Vec3b g = img.at<cv::Vec3b>(static_cast<int>(up.y()), static_cast<int>(up.x()));
  const cv::Vec3b r = img.at<cv::Vec3b>(static_cast<int>(left.y()), static_cast<int>(left.x()));
  EXPECT_GT(g[1], 150);
  EXPECT_LT(g[2], 60);
  EXPECT_GT(r[2], 150);
  EXPECT_LT(r[1], 60);
}

TEST(OverlayTest, FlashBorderFollowsCollisionsAndCrashes) {
  OverlayState s;
  cv::Mat img(180, 320, CV_8UC3, cv::Scalar(0, 0, 0));
  s.since_collision_s = 0.1;
  DrawScreenOverlays(s, &img);
  EXPECT_TRUE(Near(img.at<cv::Vec3b>(0, 160), OverlayColors::Collision(), 0));
  img.setTo(cv::Scalar(0, 0, 0));
  s.since_crash_s = 0.2;
  DrawScreenOverlays(s, &img);
  EXPECT_TRUE(Near(img.at<cv::Vec3b>(0, 160), OverlayColors::Crash(), 0));
  img.setTo(cv::Scalar(0, 0, 0));
  s.since_collision_s = s.since_crash_s = 0.31;
  DrawScreenOverlays(s, &img);
  EXPECT_TRUE(Near(img.at<cv::Vec3b>(0, 160), cv::Scalar(0, 0, 0), 0));
}

TEST(OverlayTest, DepthInsetIsTopRightWithItsBoxes) {
  OverlayState s;
  s.depth_width = 32;
  s.depth_height = 24;
  s.depth_m.assign(32 * 24, 2.0f);
  s.depth_m[0] = 0.0f;  // no depth: black
  core::BoundingBox b;
  b.u_min = 8, b.v_min = 6, b.u_max = 16, b.v_max = 18;
  s.boxes.push_back(b);
  cv::Mat img(360, 640, CV_8UC3, cv::Scalar(0, 0, 0));
  DrawScreenOverlays(s, &img);
  // inset of width 640/4 = 160 at the top right, 120 high; its centre is coloured
  const cv::Vec3b centre = img.at<cv::Vec3b>(5 + 60, 640 - 5 - 80 + 20);
  EXPECT_NE(centre, cv::Vec3b(0, 0, 0));
  EXPECT_EQ(img.at<cv::Vec3b>(100, 100), cv::Vec3b(0, 0, 0));  // left part untouched
  // the box's left edge at u = 8 of 32 -> column 640 - 5 - 160 + 40
  int box_px = 0;
  for (int r = 5 + 30; r < 5 + 90; ++r) {
    const cv::Vec3b px = img.at<cv::Vec3b>(r, 640 - 5 - 160 + 40);
    if (Near(px, OverlayColors::EllipseNow(), 0) || px == cv::Vec3b(255, 255, 255)) ++box_px;
  }
  EXPECT_GT(box_px, 50);
}

TEST(VideoTest, StillNames) {
  EXPECT_EQ(StillFileName(12.345), "still_12.3.png");
  EXPECT_EQ(StillFileName(3.0), "still_3.0.png");
}

TEST(VideoTest, ParsesVideoSizes) {
  VideoOptions o;
  ParseVideoSize("640x360", &o);
  EXPECT_EQ(o.width, 640);
  EXPECT_EQ(o.height, 360);
  for (const char* bad : {"640", "640x", "x360", "640x360x2", "640*360", "wide"}) {
    try {
      ParseVideoSize(bad, &o);
      FAIL() << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr("expected WxH, e.g. 1280x720")) << bad;
    }
  }
}

TEST(VideoTest, BadOptionsAreRejectedWithAClearMessage) {
  WorldConfig w;
  w.name = "empty";
  VideoOptions o;
  o.width = 321;
  try {
    VideoRecorder r(w, o);
    FAIL() << "odd width accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("must be even"));
  }
  o.width = 320;
  o.view = "sideways";
  try {
    VideoRecorder r(w, o);
    FAIL() << "bad view accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("expected chase or birdseye"));
  }
  o.view = "chase";
  o.path = "/proc/no_such_dir/video.mp4";
  EXPECT_ANY_THROW(VideoRecorder(w, o));
}

// PATH set to `dir` (and restored) for one test
class ScopedPath {
 public:
  explicit ScopedPath(const std::string& dir) {
    const char* old = std::getenv("PATH");
    had_ = old != nullptr;
    if (had_) old_ = old;
    ::setenv("PATH", dir.c_str(), 1);
  }
  ScopedPath(const ScopedPath&) = delete;
  ScopedPath& operator=(const ScopedPath&) = delete;
  ~ScopedPath() {
    if (had_)
      ::setenv("PATH", old_.c_str(), 1);
    else
      ::unsetenv("PATH");
  }

 private:
  bool had_ = false;
  std::string old_;
};

TEST(VideoTest, MissingFfmpegIsAClearError) {
  namespace fs = std::filesystem;
  const test::ScratchDir scratch("video_noff");
  const fs::path dir = scratch.path();
  fs::create_directories(dir / "bin");
  WorldConfig w;
  w.name = "empty";
  VideoOptions o;
  o.width = 320;
  o.height = 180;
  o.path = (dir / "video.mp4").string();
  {
    ScopedPath path((dir / "bin").string());
    try {
      VideoRecorder r(w, o);
      FAIL() << "no ffmpeg accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_THAT(e.what(), HasSubstr("ffmpeg program is not on PATH"));
      EXPECT_THAT(e.what(), HasSubstr("tools/bootstrap"));
    }
  }
  EXPECT_FALSE(fs::exists(dir / ".video.tmp.mp4"));
}

// an ffmpeg that dies at once: no SIGPIPE death, an error with its stderr,
// the MPEG-4 fallback warning (it lists no libx264), and no file left behind
TEST(VideoTest, FfmpegThatDiesIsReportedWithItsStderr) {
  namespace fs = std::filesystem;
  const test::ScratchDir scratch("video_badff");
  const fs::path dir = scratch.path();
  fs::create_directories(dir / "bin");
  {
    std::ofstream f(dir / "bin" / "ffmpeg");
    f << "#!/bin/sh\necho 'fake encoder failure' >&2\nexit 3\n";
  }
  fs::permissions(dir / "bin" / "ffmpeg", fs::perms::owner_all);
  const auto sc = scenarios::LoadScenario("scenarios/arena.yaml");
  VideoOptions vo;
  vo.width = 320;
  vo.height = 180;
  vo.path = (dir / "video.mp4").string();
  std::string what;
  {
    ScopedPath path((dir / "bin").string() + ":/usr/bin:/bin");
    VideoRecorder rec(sc.world, vo);
    EXPECT_EQ(rec.Codec(), "mp4v");
    ASSERT_EQ(rec.Warnings().size(), 1u);
    EXPECT_THAT(rec.Warnings()[0], HasSubstr("no H.264 encoder"));
    scenarios::EpisodeOptions eo;
    eo.seed = 3;
    eo.duration_s = 0.5;
    eo.observer = [&rec](const ClosedLoop& loop, const scenarios::TaskState& ts) {
      rec.OnStep(loop, ts);
    };
    try {
      (void)scenarios::RunEpisode(sc, eo);
      rec.Finish();
    } catch (const std::runtime_error& e) {
      what = e.what();
    }
  }
  EXPECT_THAT(what, HasSubstr("exited with status 3: fake encoder failure"));
  EXPECT_FALSE(fs::exists(dir / "video.mp4"));
  EXPECT_FALSE(fs::exists(dir / ".video.tmp.mp4"));
}

// the chase camera looks down at the robot from behind and above, and follows it
TEST(VideoTest, ChaseViewKeepsTheRobotInTheMiddleAndFollowsItSmoothly) {
  WorldConfig w;
  w.name = "empty";
  VideoOptions o;  // no file, no stills: nothing is opened or rendered
  VideoRecorder rec(w, o);
  OverlayState s = RobotAt(Eigen::Vector3d(1.0, 2.0, 1.2), 0.0);
  s.body_yaw_rad = 0.7;
  ViewCamera v = rec.ViewFor(s);
  Eigen::Vector2d uv;
  ASSERT_TRUE(v.Project(s.p_WB, &uv));
  EXPECT_NEAR(uv.x(), 640.0, 1.0);
  EXPECT_GT(uv.y(), 720.0 * 0.3);
  EXPECT_LT(uv.y(), 720.0 * 0.7);
  const Eigen::Vector3d eye = v.T_WC.translation();
  EXPECT_GT(eye.z(), s.p_WB.z() + 3.0);  // high above
  const Eigen::Vector2d back = (eye - s.p_WB).head<2>();
  EXPECT_LT(back.dot(Eigen::Vector2d(std::cos(0.7), std::sin(0.7))), -1.0);  // behind
  // a jump of the robot: the view moves part of the way in one frame
  s.t_s = 1.0 / 30.0;
  s.p_WB += Eigen::Vector3d(3.0, 0.0, 0.0);
  const Eigen::Vector3d eye2 = rec.ViewFor(s).T_WC.translation();
  EXPECT_GT(eye2.x() - eye.x(), 0.05);
  EXPECT_LT(eye2.x() - eye.x(), 1.0);
}

TEST(VideoTest, BirdseyeViewShowsAllOfASmallWorld) {
  WorldConfig w;
  w.name = "arena";
  w.bounds.min = Eigen::Vector2d(-3.5, -3.5);
  w.bounds.max = Eigen::Vector2d(3.5, 3.5);
  VideoOptions o;
  o.view = "birdseye";
  VideoRecorder rec(w, o);
  const ViewCamera v = rec.ViewFor(RobotAt(Eigen::Vector3d(1.0, 1.0, 1.2), 0.0));
  for (double x : {-3.5, 3.5}) {
    for (double y : {-3.5, 3.5}) {
      Eigen::Vector2d uv;
      ASSERT_TRUE(v.Project(Eigen::Vector3d(x, y, 0.0), &uv));
      EXPECT_GE(uv.x(), 0.0);
      EXPECT_LE(uv.x(), 1280.0);
      EXPECT_GE(uv.y(), 0.0);
      EXPECT_LE(uv.y(), 720.0);
    }
  }
}

// the real closed loop: the file decodes with duration x 30 +- 1 frames of the
// requested size, the still is written, and the metrics do not change
TEST(VideoTest, ArenaVideoDecodesAndChangesNoMetric) {
  namespace fs = std::filesystem;
  const test::ScratchDir scratch("video_test");
  const fs::path dir = fs::path(scratch.path()) / "run";
  const auto sc = scenarios::LoadScenario("scenarios/arena.yaml");
  scenarios::EpisodeOptions eo;
  eo.seed = 3;
  eo.duration_s = 1.0;
  const sim::RunMetrics plain = scenarios::RunEpisode(sc, eo);

  VideoOptions vo;
  vo.width = 320;
  vo.height = 180;
  vo.path = (dir / "video.mp4").string();
  vo.stills = {5.0, 0.5};  // 5 s is past the end
  VideoRecorder rec(sc.world, vo);
  eo.observer = [&rec](const ClosedLoop& loop, const scenarios::TaskState& ts) {
    rec.OnStep(loop, ts);
  };
  const sim::RunMetrics filmed = scenarios::RunEpisode(sc, eo);
  rec.Finish();
  EXPECT_EQ(filmed.ToJsonWithoutWallClock(), plain.ToJsonWithoutWallClock());
  ASSERT_EQ(rec.Warnings().size(), 1u);  // no H.264 fallback, one still missed
  EXPECT_EQ(rec.Warnings()[0], "video: no still at 5.0 s: the run ended before");
  EXPECT_EQ(rec.Codec(), "avc1");  // H.264 on this machine

  EXPECT_FALSE(fs::exists(dir / ".video.tmp.mp4"));
  // decoded back by ffprobe: H.264 of the requested size, one frame per tick
  const std::string probe = ProbeVideo(vo.path);
  EXPECT_EQ(probe, "h264,320,180," + std::to_string(rec.FramesWritten()));
  EXPECT_NEAR(rec.FramesWritten(), 30, 1);
  EXPECT_EQ(Output("ffprobe -v error -show_entries stream=codec_name,width,height -of csv=p=0 '" +
                   (dir / "still_0.5.png").string() + "'"),
            "png,320,180");
  EXPECT_FALSE(fs::exists(dir / "still_0.5.png.tmp.png"));
}

// collision clips: one MP4 per encounter up to max_clips, 3 s before to 1 s
// after its first contact, named by ClipFileName, and the metrics unchanged
TEST(VideoTest, CollisionClipsCoverEachEncounterAndChangeNoMetric) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("asaa_clip_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const auto sc = scenarios::LoadScenario("scenarios/street.yaml",
                                          {"task.goal_W=[16.0, 0.0, 1.5]", "task.timeout_s=40"});
  scenarios::EpisodeOptions eo;
  eo.seed = 1;
  eo.paradigm = "yaw_velocity";
  const sim::RunMetrics plain = scenarios::RunEpisode(sc, eo);
  ASSERT_GE(plain.collision_records.size(), 2u);  // the street's first 16 m collide on this seed

  VideoOptions vo;
  vo.width = 320;
  vo.height = 180;
  vo.max_clips = 2;
  vo.clip_dir = (dir / "clips").string();
  VideoRecorder rec(sc.world, vo);
  eo.observer = [&rec](const ClosedLoop& loop, const scenarios::TaskState& ts) { rec.OnStep(loop, ts); };
  const sim::RunMetrics filmed = scenarios::RunEpisode(sc, eo);
  rec.Finish();
  EXPECT_EQ(filmed.ToJsonWithoutWallClock(), plain.ToJsonWithoutWallClock());
  EXPECT_TRUE(rec.Warnings().empty());
  ASSERT_EQ(rec.ClipsWritten().size(), 2u);  // max_clips of them
  for (int n = 1; n <= 2; ++n) {
    const sim::CollisionRecord& c = plain.collision_records[static_cast<size_t>(n - 1)];
    const std::string path = rec.ClipsWritten()[static_cast<size_t>(n - 1)];
    EXPECT_EQ(fs::path(path).filename().string(), ClipFileName(n, c.t_s));
    // decoded back: H.264 of the size asked, up to (3 s + 1 s) x 30 frames
    const std::string probe = ProbeVideo(path);
    EXPECT_THAT(probe, ::testing::StartsWith("h264,320,180,"));
    const int frames = std::atoi(probe.substr(probe.rfind(',') + 1).c_str());
    const double before = std::min(3.0, c.t_s), after = std::min(1.0, filmed.sim_time_s - c.t_s);
    EXPECT_NEAR(frames, (before + after) * 30.0, 2.0) << path;
  }
  for (const auto& e : fs::directory_iterator(dir / "clips")) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos);
  }
  fs::remove_all(dir);
}

// clips refuse options they would ignore
TEST(VideoTest, CollisionClipsNeedTheirOwnRecorder) {
  WorldConfig w;
  VideoOptions o;
  o.max_clips = 1;
  EXPECT_THROW(VideoRecorder(w, o), std::invalid_argument);  // no clip folder
  o.clip_dir = "/tmp";
  o.stills = {1.0};
  EXPECT_THROW(VideoRecorder(w, o), std::invalid_argument);  // stills are another recorder's
  EXPECT_EQ(ClipFileName(3, 12.345), "collision_3_t12.3.mp4");
}

}  // namespace
}  // namespace asaa::sim
