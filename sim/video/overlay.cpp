#include "sim/video/overlay.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "core/units.hpp"

namespace asaa::sim {
namespace {

using ::asaa::core::kPi;
constexpr double kMaxEllipseM = 2.5;    // largest 2-sigma semi-axis drawn (m)
constexpr int kShift = 4;               // sub-pixel bits of the drawing calls
constexpr double kScale = 1 << kShift;

cv::Point ToPt(const Eigen::Vector2d& uv) {
  // pixel centres are at integer + 0.5 in the pinhole convention
  return {static_cast<int>(std::lround((uv.x() - 0.5) * kScale)),
          static_cast<int>(std::lround((uv.y() - 0.5) * kScale))};
}

// projects a world polyline; returns false when any point is behind the view
bool ProjectAll(const ViewCamera& view, const std::vector<Eigen::Vector3d>& pts_W,
                std::vector<cv::Point>* out) {
  out->clear();
  Eigen::Vector2d uv;
  for (const auto& p : pts_W) {
    if (!view.Project(p, &uv)) return false;
    // keep far-off points inside what the fixed-point drawing code accepts
    if (std::abs(uv.x()) > 1e5 || std::abs(uv.y()) > 1e5) return false;
    out->push_back(ToPt(uv));
  }
  return true;
}

// the bounding box (pixels) of fixed-point points, grown by pad, clipped to the image
cv::Rect BoundsOf(const std::vector<std::vector<cv::Point>>& polys, int pad, const cv::Size& size) {
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -(1 << 30), y1 = -(1 << 30);
  for (const auto& poly : polys) {
    for (const auto& p : poly) {
      x0 = std::min(x0, p.x >> kShift);
      y0 = std::min(y0, p.y >> kShift);
      x1 = std::max(x1, (p.x >> kShift) + 1);
      y1 = std::max(y1, (p.y >> kShift) + 1);
    }
  }
  if (x1 < x0) return {};
  const cv::Rect r(x0 - pad, y0 - pad, x1 - x0 + 2 * pad, y1 - y0 + 2 * pad);
  return r & cv::Rect(0, 0, size.width, size.height);
}

// draws with draw(layer, offset) into a copy of roi and blends it in with alpha
void Blend(cv::Mat* bgr, const cv::Rect& roi, double alpha,
           const std::function<void(cv::Mat&, const cv::Point&)>& draw) {
  if (roi.area() <= 0) return;
  cv::Mat dst = (*bgr)(roi);
  cv::Mat layer = dst.clone();
  draw(layer, cv::Point(static_cast<int>(-roi.x * kScale), static_cast<int>(-roi.y * kScale)));
  cv::addWeighted(layer, alpha, dst, 1.0 - alpha, 0.0, dst);
}

std::vector<cv::Point> Offset(const std::vector<cv::Point>& pts, const cv::Point& off) {
  std::vector<cv::Point> out(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) out[i] = pts[i] + off;
  return out;
}

// a horizontal circle of radius r around c_W
std::vector<Eigen::Vector3d> Circle(const Eigen::Vector3d& c_W, double r, int n = 48) {
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * kPi * i / n;
    pts.push_back(c_W + Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0.0));
  }
  return pts;
}

// the 2-sigma ellipse of a horizontal covariance, in the plane z = z_W; the
// symmetric 2x2 eigen-decomposition in closed form (Eigen's solver tripled
// this file's compile time)
std::vector<Eigen::Vector3d> Ellipse2Sigma(const Eigen::Vector2d& c, const Eigen::Matrix2d& cov,
                                           double z_W, int n = 64) {
  const double a = cov(0, 0), d = cov(1, 1), b = 0.5 * (cov(0, 1) + cov(1, 0));
  const double mean = 0.5 * (a + d), half_gap = std::hypot(0.5 * (a - d), b);
  const double sd_major = std::sqrt(std::max(mean + half_gap, 1e-8));
  const double sd_minor = std::sqrt(std::max(mean - half_gap, 1e-8));
  const double theta = 0.5 * std::atan2(2.0 * b, a - d);  // major axis from x
  const Eigen::Vector2d u(std::cos(theta), std::sin(theta)), v(-u.y(), u.x());
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n; ++i) {
    const double t = 2.0 * kPi * i / n;
    const Eigen::Vector2d q = c + 2.0 * (sd_major * std::cos(t) * u + sd_minor * std::sin(t) * v);
    pts.emplace_back(q.x(), q.y(), z_W);
  }
  return pts;
}

// red (0) -> yellow (0.5) -> green (1), BGR
cv::Scalar SudColor(double v) {
  v = std::clamp(v, 0.0, 1.0);
  const double r = v < 0.5 ? 255.0 : 255.0 * (1.0 - v) * 2.0;
  const double g = v < 0.5 ? 255.0 * v * 2.0 : 255.0;
  return {40.0, g, r};
}

void DrawSudRing(const OverlayState& s, const ViewCamera& view, cv::Mat* bgr) {
  if (s.sud_values.empty() || s.sud_values.size() != s.sud_dirs_rad.size()) return;
  const double r_in = 0.55, r_out = 0.8;  // (m)
  const double half =
      0.5 * (s.sud_step_rad > 0.0 ? s.sud_step_rad : 2.0 * kPi / s.sud_values.size());
  const double gap = std::min(0.04, 0.2 * half);  // (rad) between sectors
  std::vector<std::vector<cv::Point>> polys;
  std::vector<cv::Scalar> colors;
  const int arc_n = 6;
  for (size_t i = 0; i < s.sud_values.size(); ++i) {
    std::vector<Eigen::Vector3d> pts;
    const double a0 = s.sud_dirs_rad[i] - half + gap, a1 = s.sud_dirs_rad[i] + half - gap;
    for (int k = 0; k <= arc_n; ++k) {
      const double a = a0 + (a1 - a0) * k / arc_n;
      pts.push_back(s.p_WB + Eigen::Vector3d(r_out * std::cos(a), r_out * std::sin(a), 0.0));
    }
    for (int k = arc_n; k >= 0; --k) {
      const double a = a0 + (a1 - a0) * k / arc_n;
      pts.push_back(s.p_WB + Eigen::Vector3d(r_in * std::cos(a), r_in * std::sin(a), 0.0));
    }
    std::vector<cv::Point> px;
    if (!ProjectAll(view, pts, &px)) continue;
    polys.push_back(px);
    colors.push_back(SudColor(s.sud_values[i]));
  }
  Blend(bgr, BoundsOf(polys, 2, bgr->size()), 0.75, [&](cv::Mat& m, const cv::Point& off) {
    for (size_t i = 0; i < polys.size(); ++i) {
      const std::vector<std::vector<cv::Point>> one{Offset(polys[i], off)};
      cv::fillPoly(m, one, colors[i], cv::LINE_AA, kShift);
    }
  });
}

void DrawWedge(const OverlayState& s, const ViewCamera& view, cv::Mat* bgr) {
  std::vector<Eigen::Vector3d> pts{s.p_WC};
  const int n = 24;
  for (int k = 0; k <= n; ++k) {
    const double a = s.head_yaw_W_rad - 0.5 * s.hfov_rad + s.hfov_rad * k / n;
    pts.push_back(s.p_WC + s.fov_length_m * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0));
  }
  std::vector<cv::Point> px;
  if (!ProjectAll(view, pts, &px)) return;
  const std::vector<std::vector<cv::Point>> polys{px};
  Blend(bgr, BoundsOf(polys, 3, bgr->size()), 0.35, [&](cv::Mat& m, const cv::Point& off) {
    cv::fillPoly(m, std::vector<std::vector<cv::Point>>{Offset(px, off)}, OverlayColors::Wedge(),
                 cv::LINE_AA, kShift);
  });
  cv::polylines(*bgr, polys, true, OverlayColors::Wedge(), 1, cv::LINE_AA, kShift);
}

void DrawTrail(const OverlayState& s, const ViewCamera& view, cv::Mat* bgr) {
  const size_t n = s.trail_W.size();
  Eigen::Vector2d a, b;
  for (size_t i = 1; i < n; ++i) {
    if (!view.Project(s.trail_W[i - 1], &a) || !view.Project(s.trail_W[i], &b)) continue;
    const double w = static_cast<double>(i) / static_cast<double>(n);  // newer: brighter
    const cv::Scalar c(255.0 * (0.3 + 0.7 * w), 255.0 * (0.3 + 0.7 * w), 255.0 * (0.3 + 0.7 * w));
    cv::line(*bgr, ToPt(a), ToPt(b), c, 2, cv::LINE_AA, kShift);
  }
}

void DrawCandidates(const OverlayState& s, const ViewCamera& view, cv::Mat* bgr) {
  std::vector<std::pair<std::vector<cv::Point>, cv::Scalar>> lines;
  for (const auto& c : s.candidates) {
    std::vector<cv::Point> px;
    if (!ProjectAll(view, {s.candidates_from_W, c.end_W}, &px)) continue;
    cv::Scalar col(150, 150, 150);
    if (c.status == OverlayCandidate::Status::kSafe) col = cv::Scalar(60, 220, 60);
    if (c.status == OverlayCandidate::Status::kUnsafe) col = cv::Scalar(60, 60, 230);
    lines.emplace_back(px, col);
  }
  std::vector<std::vector<cv::Point>> all;
  for (const auto& l : lines) all.push_back(l.first);
  Blend(bgr, BoundsOf(all, 3, bgr->size()), 0.5, [&](cv::Mat& m, const cv::Point& off) {
    for (const auto& l : lines) {
      cv::line(m, l.first[0] + off, l.first[1] + off, l.second, 1, cv::LINE_AA, kShift);
      cv::circle(m, l.first[1] + off, static_cast<int>(2 * kScale), l.second, cv::FILLED,
                 cv::LINE_AA, kShift);
    }
  });
}

void DrawChosen(const OverlayState& s, const ViewCamera& view, cv::Mat* bgr) {
  if (s.chosen_W.size() < 2) return;
  std::vector<cv::Point> px;
  if (!ProjectAll(view, s.chosen_W, &px)) return;
  cv::polylines(*bgr, std::vector<std::vector<cv::Point>>{px}, false, cv::Scalar(0, 0, 0), 5,
                cv::LINE_AA, kShift);
  cv::polylines(*bgr, std::vector<std::vector<cv::Point>>{px}, false, OverlayColors::Chosen(), 3,
                cv::LINE_AA, kShift);
}

void DrawGoal(const OverlayState& s, const ViewCamera& view, cv::Mat* bgr) {
  if (!s.has_goal) return;
  std::vector<cv::Point> ring, ground, stem;
  const Eigen::Vector3d g0(s.goal_W.x(), s.goal_W.y(), 0.0);
  if (ProjectAll(view, Circle(g0, 0.3), &ground)) {
    cv::polylines(*bgr, std::vector<std::vector<cv::Point>>{ground}, true, OverlayColors::Goal(), 1,
                  cv::LINE_AA, kShift);
  }
  if (ProjectAll(view, {g0, s.goal_W}, &stem)) {
    cv::line(*bgr, stem[0], stem[1], OverlayColors::Goal(), 1, cv::LINE_AA, kShift);
  }
  if (ProjectAll(view, Circle(s.goal_W, 0.2), &ring)) {
    cv::fillPoly(*bgr, std::vector<std::vector<cv::Point>>{ring}, OverlayColors::Goal(),
                 cv::LINE_AA, kShift);
    cv::polylines(*bgr, std::vector<std::vector<cv::Point>>{ring}, true, cv::Scalar(255, 255, 255),
                  2, cv::LINE_AA, kShift);
  }
}

void DrawTracks(const OverlayState& s, const ViewCamera& view, cv::Mat* bgr) {
  for (const auto& tr : s.tracks) {
    const double z = tr.ground_z_m;
    std::vector<cv::Point> foot, now, next, arrow;
    const bool ok_foot = ProjectAll(
        view, Circle(Eigen::Vector3d(tr.p_now_W.x(), tr.p_now_W.y(), z), tr.radius_m), &foot);
    // ellipses wider than kMaxEllipseM (long-unseen tracks) say nothing useful: left out
    auto small = [](const Eigen::Matrix2d& P) {
      return 2.0 * std::sqrt(std::max(
                       0.0, 0.5 * (P.trace() + std::hypot(P(0, 0) - P(1, 1), 2.0 * P(0, 1))))) <=
             kMaxEllipseM;
    };
    const bool ok_now = small(tr.cov_now) &&
                        ProjectAll(view, Ellipse2Sigma(tr.p_now_W.head<2>(), tr.cov_now, z), &now);
    const bool ok_next =
        small(tr.cov_next) &&
        ProjectAll(view, Ellipse2Sigma(tr.p_next_W.head<2>(), tr.cov_next, z), &next);
    const bool ok_arrow = ProjectAll(view,
                                     {Eigen::Vector3d(tr.p_now_W.x(), tr.p_now_W.y(), z),
                                      Eigen::Vector3d(tr.p_next_W.x(), tr.p_next_W.y(), z)},
                                     &arrow);
    const cv::Scalar c_foot_grey(120, 120, 120), c_now_grey(170, 170, 170);
    if (tr.faded) {
      // not seen lately: footprint and current ellipse only, grey and faint
      Blend(bgr, BoundsOf({foot, now}, 4, bgr->size()), 0.45,
            [&](cv::Mat& m, const cv::Point& off) {
              if (ok_foot)
                cv::polylines(m, std::vector<std::vector<cv::Point>>{Offset(foot, off)}, true,
                              c_foot_grey, 1, cv::LINE_AA, kShift);
              if (ok_now)
                cv::polylines(m, std::vector<std::vector<cv::Point>>{Offset(now, off)}, true,
                              c_now_grey, 2, cv::LINE_AA, kShift);
            });
      continue;
    }
    // +1 s: translucent ellipse and an arrow from now
    Blend(bgr, BoundsOf({next, arrow}, 4, bgr->size()), 0.5, [&](cv::Mat& m, const cv::Point& off) {
      if (ok_next)
        cv::polylines(m, std::vector<std::vector<cv::Point>>{Offset(next, off)}, true,
                      OverlayColors::EllipseNext(), 1, cv::LINE_AA, kShift);
      if (ok_arrow)
        cv::arrowedLine(m, arrow[0] + off, arrow[1] + off, OverlayColors::EllipseNext(), 2,
                        cv::LINE_AA, kShift, 0.25);
    });
    if (ok_foot)
      cv::polylines(*bgr, std::vector<std::vector<cv::Point>>{foot}, true,
                    cv::Scalar(255, 255, 255), 1, cv::LINE_AA, kShift);
    if (ok_now)
      cv::polylines(*bgr, std::vector<std::vector<cv::Point>>{now}, true,
                    OverlayColors::EllipseNow(), 2, cv::LINE_AA, kShift);
  }
}

void DrawRobot(const OverlayState& s, const ViewCamera& view, cv::Mat* bgr) {
  // a shadow stem to the ground, four arms and rotor discs, a heading tick
  std::vector<cv::Point> stem;
  if (ProjectAll(view, {Eigen::Vector3d(s.p_WB.x(), s.p_WB.y(), 0.0), s.p_WB}, &stem)) {
    cv::line(*bgr, stem[0], stem[1], cv::Scalar(40, 40, 40), 1, cv::LINE_AA, kShift);
    cv::circle(*bgr, stem[0], static_cast<int>(3 * kScale), cv::Scalar(40, 40, 40), cv::FILLED,
               cv::LINE_AA, kShift);
  }
  const Eigen::Matrix2d R = Eigen::Rotation2Dd(s.body_yaw_rad).toRotationMatrix();
  const std::array<Eigen::Vector2d, 4> rotors{
      Eigen::Vector2d(0.13, -0.22), Eigen::Vector2d(-0.13, 0.20), Eigen::Vector2d(0.13, 0.22),
      Eigen::Vector2d(-0.13, -0.20)};
  Eigen::Vector2d c;
  if (!view.Project(s.p_WB, &c)) return;
  for (const auto& r : rotors) {
    const Eigen::Vector2d q = s.p_WB.head<2>() + R * r;
    std::vector<cv::Point> disc;
    const Eigen::Vector3d q3(q.x(), q.y(), s.p_WB.z());
    std::vector<cv::Point> arm;
    if (ProjectAll(view, {s.p_WB, q3}, &arm)) {
      cv::line(*bgr, arm[0], arm[1], cv::Scalar(20, 20, 20), 3, cv::LINE_AA, kShift);
    }
    if (ProjectAll(view, Circle(q3, 0.09, 16), &disc)) {
      cv::fillPoly(*bgr, std::vector<std::vector<cv::Point>>{disc}, cv::Scalar(210, 210, 210),
                   cv::LINE_AA, kShift);
      cv::polylines(*bgr, std::vector<std::vector<cv::Point>>{disc}, true, cv::Scalar(20, 20, 20),
                    1, cv::LINE_AA, kShift);
    }
  }
  cv::circle(*bgr, ToPt(c), static_cast<int>(4 * kScale), cv::Scalar(0, 80, 255), cv::FILLED,
             cv::LINE_AA, kShift);
}

void DrawInset(const OverlayState& s, cv::Mat* bgr) {
  if (s.depth_width <= 0 || s.depth_height <= 0 ||
      s.depth_m.size() != static_cast<size_t>(s.depth_width) * s.depth_height) {
    return;
  }
  const int margin = std::max(4, bgr->cols / 128);
  const int w = std::max(16, bgr->cols / 4);
  const int h = std::max(12, w * s.depth_height / s.depth_width);
  if (w + 2 * margin > bgr->cols || h + 2 * margin > bgr->rows) return;
  // near: warm, far: cold; no depth: black
  cv::Mat gray(s.depth_height, s.depth_width, CV_8UC1);
  cv::Mat invalid(s.depth_height, s.depth_width, CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < s.depth_height; ++v) {
    for (int u = 0; u < s.depth_width; ++u) {
      const float d = s.depth_m[static_cast<size_t>(v) * s.depth_width + u];
      const bool ok = std::isfinite(d) && d > 0.0f;
      const double x = ok ? std::clamp(1.0 - d / s.max_depth_m, 0.0, 1.0) : 0.0;
      gray.at<uint8_t>(v, u) = static_cast<uint8_t>(std::lround(255.0 * x));
      invalid.at<uint8_t>(v, u) = ok ? 0 : 255;
    }
  }
  cv::Mat color;
  cv::applyColorMap(gray, color, cv::COLORMAP_TURBO);
  color.setTo(cv::Scalar(0, 0, 0), invalid);
  const cv::Rect roi(bgr->cols - margin - w, margin, w, h);
  cv::Mat dst = (*bgr)(roi);
  cv::resize(color, dst, dst.size(), 0.0, 0.0, cv::INTER_NEAREST);
  const double sx = static_cast<double>(w) / s.depth_width,
               sy = static_cast<double>(h) / s.depth_height;
  for (const auto& b : s.boxes) {
    const cv::Point p0(static_cast<int>(std::lround(b.u_min * sx)),
                       static_cast<int>(std::lround(b.v_min * sy)));
    const cv::Point p1(static_cast<int>(std::lround(b.u_max * sx)),
                       static_cast<int>(std::lround(b.v_max * sy)));
    cv::rectangle(dst, p0, p1, cv::Scalar(255, 255, 255), 2, cv::LINE_8);
    cv::rectangle(dst, p0, p1, OverlayColors::EllipseNow(), 1, cv::LINE_8);
  }
  cv::rectangle(*bgr, roi, cv::Scalar(255, 255, 255), 1);
  const double fs = 0.4 * bgr->rows / 720.0 + 0.1;
  cv::putText(*bgr, "depth + detections",
              cv::Point(roi.x + 4, roi.y + roi.height + static_cast<int>(16 * fs / 0.5)),
              cv::FONT_HERSHEY_SIMPLEX, fs, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
}

void DrawStatus(const OverlayState& s, cv::Mat* bgr) {
  char line[256];
  std::snprintf(line, sizeof(line), "t %.1f s   %s   %.2f m/s   collisions %d   crashes %d", s.t_s,
                s.paradigm.c_str(), s.speed_mps, s.collisions, s.crashes);
  const double fs = 0.7 * bgr->rows / 720.0;
  const int thick = std::max(1, static_cast<int>(std::lround(2.0 * bgr->rows / 720.0)));
  int base = 0;
  const cv::Size ts = cv::getTextSize(line, cv::FONT_HERSHEY_SIMPLEX, fs, thick, &base);
  const int pad = std::max(3, bgr->rows / 90);
  const cv::Rect bar(0, bgr->rows - ts.height - base - 2 * pad,
                     std::min(bgr->cols, ts.width + 2 * pad), ts.height + base + 2 * pad);
  Blend(bgr, bar & cv::Rect(0, 0, bgr->cols, bgr->rows), 0.6,
        [&](cv::Mat& m, const cv::Point&) { m.setTo(cv::Scalar(0, 0, 0)); });
  cv::putText(*bgr, line, cv::Point(pad, bgr->rows - pad - base), cv::FONT_HERSHEY_SIMPLEX, fs,
              cv::Scalar(255, 255, 255), thick, cv::LINE_AA);
}

void DrawLegend(const OverlayState& s, cv::Mat* bgr) {
  if (!s.legend) return;
  const double k = bgr->rows / 720.0;
  const double fs = 0.45 * k;
  const int row = std::max(8, static_cast<int>(std::lround(20 * k)));
  const int sw = std::max(8, static_cast<int>(std::lround(28 * k)));  // swatch width
  struct Item {
    const char* text;
    cv::Scalar color;
    int kind;  // 0 line, 1 filled box, 2 ring
  };
  const Item items[] = {
      {"chosen primitive", OverlayColors::Chosen(), 0},
      {"candidates: safe / unchecked / unsafe", cv::Scalar(60, 220, 60), 0},
      {"camera FOV (true head yaw)", OverlayColors::Wedge(), 1},
      {"track 2-sigma now / +1 s", OverlayColors::EllipseNow(), 2},
      {"SUD: 0 (red) .. 1 (green)", SudColor(1.0), 1},
      {"goal", OverlayColors::Goal(), 1},
  };
  const int n = static_cast<int>(sizeof(items) / sizeof(items[0]));
  int width = 0, base = 0;
  for (const Item& it : items) {
    width = std::max(width, cv::getTextSize(it.text, cv::FONT_HERSHEY_SIMPLEX, fs, 1, &base).width);
  }
  const int pad = std::max(3, row / 4);
  const cv::Rect box(bgr->cols - width - sw - 4 * pad, bgr->rows - n * row - 2 * pad,
                     width + sw + 3 * pad, n * row + pad);
  if (box.x < 0 || box.y < 0) return;
  Blend(bgr, box, 0.55, [&](cv::Mat& m, const cv::Point&) { m.setTo(cv::Scalar(0, 0, 0)); });
  for (int i = 0; i < n; ++i) {
    const int y = box.y + pad + i * row + row / 2;
    const int x = box.x + pad;
    const Item& it = items[i];
    if (it.kind == 0 && i == 1) {
      const int third = sw / 3;
      cv::line(*bgr, {x, y}, {x + third, y}, cv::Scalar(60, 220, 60), 2, cv::LINE_AA);
      cv::line(*bgr, {x + third, y}, {x + 2 * third, y}, cv::Scalar(150, 150, 150), 2, cv::LINE_AA);
      cv::line(*bgr, {x + 2 * third, y}, {x + sw, y}, cv::Scalar(60, 60, 230), 2, cv::LINE_AA);
    } else if (it.kind == 0) {
      cv::line(*bgr, {x, y}, {x + sw, y}, it.color, 3, cv::LINE_AA);
    } else if (it.kind == 1) {
      cv::rectangle(*bgr, cv::Rect(x, y - row / 3, sw, 2 * (row / 3)), it.color, cv::FILLED);
    } else {
      cv::ellipse(*bgr, cv::Point(x + sw / 4, y), cv::Size(sw / 4, row / 3), 0.0, 0.0, 360.0,
                  it.color, 2, cv::LINE_AA);
      cv::ellipse(*bgr, cv::Point(x + 3 * sw / 4, y), cv::Size(sw / 4, row / 3), 0.0, 0.0, 360.0,
                  OverlayColors::EllipseNext(), 1, cv::LINE_AA);
    }
    cv::putText(*bgr, it.text, cv::Point(x + sw + pad, y + row / 4), cv::FONT_HERSHEY_SIMPLEX, fs,
                cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  }
}

void DrawFlash(const OverlayState& s, cv::Mat* bgr) {
  const bool crash = s.since_crash_s >= 0.0 && s.since_crash_s < s.flash_s;
  const bool coll = s.since_collision_s >= 0.0 && s.since_collision_s < s.flash_s;
  if (!crash && !coll) return;
  const int t = std::max(4, bgr->rows / 60);
  cv::rectangle(*bgr, cv::Rect(0, 0, bgr->cols, bgr->rows),
                crash ? OverlayColors::Crash() : OverlayColors::Collision(), 2 * t);
}


}  // namespace

bool ViewCamera::Project(const Eigen::Vector3d& p_W, Eigen::Vector2d* uv) const {
  const Eigen::Vector3d p_C = T_WC.inverse() * p_W;
  if (p_C.x() < 0.05) return false;
  return K.Project(p_C, uv);
}

ViewCamera LookAtCamera(const Eigen::Vector3d& eye_W, const Eigen::Vector3d& target_W,
                        const Eigen::Vector3d& up_W, int width, int height, double hfov_rad) {
  // C is FLU: x forward, y left = up x forward, z = x cross y
  const Eigen::Vector3d x = (target_W - eye_W).normalized();
  Eigen::Vector3d y = up_W.cross(x);
  if (y.norm() < 1e-9) y = Eigen::Vector3d::UnitZ().cross(x);
  if (y.norm() < 1e-9) y = Eigen::Vector3d::UnitY();
  y.normalize();
  const Eigen::Vector3d z = x.cross(y);
  ViewCamera v;
  v.T_WC.linear().col(0) = x;
  v.T_WC.linear().col(1) = y;
  v.T_WC.linear().col(2) = z;
  v.T_WC.translation() = eye_W;
  v.K = core::CameraIntrinsics::FromFov(width, height, hfov_rad);
  return v;
}

void DrawWorldOverlays(const OverlayState& s, const ViewCamera& view, cv::Mat* bgr) {
  if (bgr->type() != CV_8UC3) throw std::invalid_argument("video: overlays need a CV_8UC3 image");
  DrawSudRing(s, view, bgr);
  DrawWedge(s, view, bgr);
  DrawTrail(s, view, bgr);
  DrawCandidates(s, view, bgr);
  DrawChosen(s, view, bgr);
  DrawTracks(s, view, bgr);
  DrawGoal(s, view, bgr);
  DrawRobot(s, view, bgr);
}

void DrawScreenOverlays(const OverlayState& s, cv::Mat* bgr) {
  if (bgr->type() != CV_8UC3) throw std::invalid_argument("video: overlays need a CV_8UC3 image");
  DrawInset(s, bgr);
  DrawStatus(s, bgr);
  DrawLegend(s, bgr);
  DrawFlash(s, bgr);
}

void DrawFrameOverlays(const OverlayState& s, const ViewCamera& view, cv::Mat* bgr) {
  DrawWorldOverlays(s, view, bgr);
  DrawScreenOverlays(s, bgr);
}

}  // namespace asaa::sim
