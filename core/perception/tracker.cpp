#include "core/perception/tracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Cholesky>

#include "core/perception/hungarian.hpp"

namespace asaa::core {

Eigen::Matrix3d Track::PositionCovariance() const {
  Eigen::Matrix3d C;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) C(r, c) = P(2 * r, 2 * c);
  return C;
}

Tracker::Tracker(const TrackerParams& params) : params_(params) {
  if (!(params_.meas_sigma_m > 0.0)) throw std::invalid_argument("tracker.meas_sigma_m must be > 0");
  if (params_.confirm_hits < 1) throw std::invalid_argument("tracker.confirm_hits must be >= 1");
}

void Tracker::Predict(Track* tr, double t) const {
  const double dt = t - tr->last_update_s;
  if (!(dt > 0.0)) return;
  // eq:prediction per axis: F = [[1, dt], [0, 1]]; eq:covariance as process noise
  const double q = params_.accel_sigma_mps2 * params_.accel_sigma_mps2;
  const double dt2 = dt * dt;
  Eigen::Matrix2d F;
  F << 1.0, dt, 0.0, 1.0;
  Eigen::Matrix2d Q;
  Q << 0.25 * dt2 * dt2, 0.5 * dt2 * dt, 0.5 * dt2 * dt, dt2;
  Q *= q;
  Eigen::Matrix<double, 6, 6> Fb = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 6> Qb = Eigen::Matrix<double, 6, 6>::Zero();
  for (int a = 0; a < 3; ++a) {
    Fb.block<2, 2>(2 * a, 2 * a) = F;
    Qb.block<2, 2>(2 * a, 2 * a) = Q;
  }
  tr->x = Fb * tr->x;
  tr->P = Fb * tr->P * Fb.transpose() + Qb;
  tr->last_update_s = t;
}

void Tracker::Update(double t, const std::vector<LiftedObstacle>& detections) {
  for (auto& tr : tracks_) Predict(&tr, t);

  // squared Mahalanobis distances, tracks x detections
  const double r2 = params_.meas_sigma_m * params_.meas_sigma_m;
  const auto nt = static_cast<Eigen::Index>(tracks_.size());
  const auto nd = static_cast<Eigen::Index>(detections.size());
  const double kInf = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd d2(nt, nd);
  for (Eigen::Index i = 0; i < nt; ++i) {
    const Track& tr = tracks_[static_cast<std::size_t>(i)];
    const Eigen::LLT<Eigen::Matrix3d> S_llt(tr.PositionCovariance() + r2 * Eigen::Matrix3d::Identity());
    const Eigen::Vector3d p = tr.Position();
    for (Eigen::Index j = 0; j < nd; ++j) {
      const Eigen::Vector3d y = detections[static_cast<std::size_t>(j)].p_W - p;
      d2(i, j) = y.dot(S_llt.solve(y));  // NaN for a non-finite detection: infeasible
    }
  }

  // first pass: Hungarian on the gated distances
  std::vector<int> match = SolveAssignment(d2, std::nextafter(params_.gate_chi2, kInf));  // d2 <= gate is feasible
  std::vector<char> det_used(detections.size(), 0);
  for (int j : match)
    if (j >= 0) det_used[static_cast<std::size_t>(j)] = 1;
  // second pass: leftovers against leftovers with the wider gate
  if (params_.second_gate_chi2 > params_.gate_chi2) {
    Eigen::MatrixXd c2 = Eigen::MatrixXd::Constant(nt, nd, kInf);
    bool any = false;
    for (Eigen::Index i = 0; i < nt; ++i) {
      if (match[static_cast<std::size_t>(i)] >= 0) continue;
      for (Eigen::Index j = 0; j < nd; ++j) {
        if (det_used[static_cast<std::size_t>(j)] || d2(i, j) > params_.second_gate_chi2) continue;
        c2(i, j) = d2(i, j);
        any = true;
      }
    }
    if (any) {
      const std::vector<int> m2 = SolveAssignment(c2);
      for (Eigen::Index i = 0; i < nt; ++i) {
        const int j = m2[static_cast<std::size_t>(i)];
        if (j < 0) continue;
        match[static_cast<std::size_t>(i)] = j;
        det_used[static_cast<std::size_t>(j)] = 1;
      }
    }
  }

  // Kalman update of matched tracks (H picks the positions)
  for (Eigen::Index i = 0; i < nt; ++i) {
    const int j = match[static_cast<std::size_t>(i)];
    if (j < 0) continue;
    Track& tr = tracks_[static_cast<std::size_t>(i)];
    const LiftedObstacle& det = detections[static_cast<std::size_t>(j)];
    Eigen::Matrix<double, 6, 3> PHt;  // P H^T
    for (int c = 0; c < 3; ++c) PHt.col(c) = tr.P.col(2 * c);
    const Eigen::Vector3d y = det.p_W - tr.Position();
    const Eigen::Matrix3d S = tr.PositionCovariance() + r2 * Eigen::Matrix3d::Identity();
    const Eigen::Matrix<double, 6, 3> Kg = S.llt().solve(PHt.transpose()).transpose();
    tr.x += Kg * y;
    // Joseph form keeps P symmetric positive definite
    Eigen::Matrix<double, 6, 6> IKH = Eigen::Matrix<double, 6, 6>::Identity();
    for (int c = 0; c < 3; ++c) IKH.col(2 * c) -= Kg.col(c);
    tr.P = IKH * tr.P * IKH.transpose() + r2 * Kg * Kg.transpose();
    tr.P = 0.5 * (tr.P + tr.P.transpose()).eval();
    // cylinder size: running mean
    tr.hits += 1;
    tr.radius_m += (det.radius_m - tr.radius_m) / tr.hits;
    tr.height_m += (det.height_m - tr.height_m) / tr.hits;
    tr.last_seen_s = std::max(tr.last_seen_s, t);
    if (tr.hits >= params_.confirm_hits) tr.confirmed = true;
  }

  // spawn tentative tracks for unmatched detections
  const double pv = params_.init_vel_sigma_mps * params_.init_vel_sigma_mps;
  for (std::size_t j = 0; j < detections.size(); ++j) {
    if (det_used[j]) continue;
    const LiftedObstacle& det = detections[j];
    if (!det.p_W.allFinite()) continue;  // never seed a track with NaN
    Track tr;
    tr.id = next_id_++;
    tr.hits = 1;
    tr.confirmed = tr.hits >= params_.confirm_hits;
    tr.last_update_s = t;
    tr.last_seen_s = t;
    tr.x << det.p_W.x(), 0.0, det.p_W.y(), 0.0, det.p_W.z(), 0.0;
    tr.P.setZero();
    for (int a = 0; a < 3; ++a) {
      tr.P(2 * a, 2 * a) = r2;
      tr.P(2 * a + 1, 2 * a + 1) = pv;
    }
    tr.radius_m = det.radius_m;
    tr.height_m = det.height_m;
    tracks_.push_back(tr);
  }

  // merge tracks that describe one person: keep the one seen last, then the
  // confirmed one, then the one with more hits, then the older one
  if (params_.merge_distance_m > 0.0) {
    const double m2 = params_.merge_distance_m * params_.merge_distance_m;
    auto better = [](const Track& a, const Track& b) {
      if (a.last_seen_s != b.last_seen_s) return a.last_seen_s > b.last_seen_s;
      if (a.confirmed != b.confirmed) return a.confirmed;
      if (a.hits != b.hits) return a.hits > b.hits;
      return a.id < b.id;
    };
    std::vector<bool> drop(tracks_.size(), false);
    for (std::size_t i = 0; i < tracks_.size(); ++i) {
      for (std::size_t j = i + 1; j < tracks_.size() && !drop[i]; ++j) {
        if (drop[j]) continue;
        const Eigen::Vector2d d = tracks_[i].Position().head<2>() - tracks_[j].Position().head<2>();
        if (d.squaredNorm() >= m2) continue;
        if (better(tracks_[i], tracks_[j])) {
          drop[j] = true;
        } else {
          drop[i] = true;
        }
      }
    }
    std::size_t k = 0;
    for (std::size_t i = 0; i < tracks_.size(); ++i)
      if (!drop[i]) tracks_[k++] = tracks_[i];
    tracks_.resize(k);
  }

  // delete stale tracks
  tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(),
                               [&](const Track& tr) {
                                 const double unseen = t - tr.last_seen_s;
                                 return tr.confirmed ? unseen > params_.delete_after_s
                                                     : unseen > params_.tentative_timeout_s;
                               }),
                tracks_.end());
}

std::vector<ObstaclePrediction> Tracker::Predictions(double t_now) const {
  std::vector<ObstaclePrediction> out;
  const double q = params_.accel_sigma_mps2 * params_.accel_sigma_mps2;
  for (const Track& tr : tracks_) {
    if (!tr.confirmed || t_now - tr.last_seen_s > params_.predict_timeout_s) continue;
    if (tr.Velocity().head<2>().norm() > params_.max_speed_mps) continue;  // a wrong association
    ObstaclePrediction o;
    o.id = tr.id;
    o.stamp_s = tr.last_update_s;
    o.p_W = tr.Position();
    o.v_W = tr.Velocity();
    o.P_W = tr.PositionCovariance();
    o.accel_var = Eigen::Vector3d::Constant(q);
    o.radius_m = tr.radius_m;
    o.height_m = tr.height_m;
    o.last_seen_s = tr.last_seen_s;
    out.push_back(o);
  }
  return out;
}

}  // namespace asaa::core
