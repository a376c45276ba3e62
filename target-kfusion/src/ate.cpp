#include "kfusion/ate.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <stdexcept>

namespace kfusion {

std::vector<StampedPose> readTumTrajectory(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open trajectory file");
  std::map<double, StampedPose> byStamp;
  std::string line;
  int lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::replace(line.begin(), line.end(), '\t', ' ');
    const auto first = line.find_first_not_of(" \r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    std::vector<double> v;
    std::string tok;
    while (fields >> tok) {
      if (tok == "\r") continue;
      try {
        std::size_t used = 0;
        v.push_back(std::stod(tok, &used));
        if (used != tok.size() && tok.substr(used) != "\r") throw std::invalid_argument(tok);
        if (!std::isfinite(v.back())) throw std::invalid_argument(tok);
      } catch (const std::exception&) {
        throw std::runtime_error(path + ":" + std::to_string(lineNo) + ": not a number: '" + tok +
                                 "'");
      }
    }
    if (v.size() != 4 && v.size() != 8) {
      throw std::runtime_error(path + ":" + std::to_string(lineNo) +
                               ": expected 'timestamp tx ty tz" + " [qx qy qz qw]', got " +
                               std::to_string(v.size()) + " values");
    }
    StampedPose p;
    p.stamp = v[0];
    p.t = {v[1], v[2], v[3]};
    if (v.size() == 8) p.q = {v[4], v[5], v[6], v[7]};
    byStamp[p.stamp] = p;
  }
  if (byStamp.empty()) throw std::runtime_error(path + ": no poses (an empty trajectory file)");
  std::vector<StampedPose> out;
  out.reserve(byStamp.size());
  for (auto& [stamp, pose] : byStamp) out.push_back(pose);
  return out;
}

void writeTumTrajectory(const std::string& path, const std::vector<StampedPose>& poses) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write trajectory file");
  out << "# timestamp tx ty tz qx qy qz qw\n" << std::fixed;
  for (const auto& p : poses) {
    out << std::setprecision(6) << p.stamp << std::setprecision(7);
    for (double x : p.t) out << ' ' << x;
    for (double x : p.q) out << ' ' << x;
    out << '\n';
  }
  if (!out) throw std::runtime_error(path + ": write failed");
}

std::vector<std::pair<std::size_t, std::size_t>> associate(const std::vector<StampedPose>& first,
                                                           const std::vector<StampedPose>& second,
                                                           double offset, double maxDifference) {
  // Only pairs inside the window can be chosen, so candidates come from a sorted sweep
  // rather than all n*m pairs; the greedy choice over them is evaluate_ate.py's.
  struct Candidate {
    double diff;
    std::size_t a, b;
  };
  std::vector<Candidate> candidates;
  std::vector<double> secondStamps(second.size());
  for (std::size_t j = 0; j < second.size(); ++j) secondStamps[j] = second[j].stamp + offset;
  std::vector<std::size_t> order(second.size());
  for (std::size_t j = 0; j < order.size(); ++j) order[j] = j;
  std::sort(order.begin(), order.end(),
            [&](std::size_t l, std::size_t r) { return secondStamps[l] < secondStamps[r]; });
  std::vector<double> sorted(order.size());
  for (std::size_t j = 0; j < order.size(); ++j) sorted[j] = secondStamps[order[j]];
  for (std::size_t i = 0; i < first.size(); ++i) {
    const double a = first[i].stamp;
    auto it = std::lower_bound(sorted.begin(), sorted.end(), a - maxDifference);
    for (; it != sorted.end() && *it <= a + maxDifference; ++it) {
      const double d = std::fabs(a - *it);
      if (d < maxDifference) candidates.push_back({d, i, order[it - sorted.begin()]});
    }
  }
  std::sort(candidates.begin(), candidates.end(), [&](const Candidate& l, const Candidate& r) {
    if (l.diff != r.diff) return l.diff < r.diff;
    if (first[l.a].stamp != first[r.a].stamp) return first[l.a].stamp < first[r.a].stamp;
    return second[l.b].stamp < second[r.b].stamp;
  });
  std::vector<char> usedA(first.size(), 0), usedB(second.size(), 0);
  std::vector<std::pair<std::size_t, std::size_t>> matches;
  for (const auto& c : candidates) {
    if (usedA[c.a] || usedB[c.b]) continue;
    usedA[c.a] = usedB[c.b] = 1;
    matches.emplace_back(c.a, c.b);
  }
  std::sort(matches.begin(), matches.end());
  return matches;
}

AteResult alignAndMeasure(const std::vector<std::array<double, 3>>& model,
                          const std::vector<std::array<double, 3>>& data) {
  if (model.size() != data.size() || model.empty()) {
    throw std::runtime_error("ATE: need the same, non-zero number of model and data points");
  }
  const std::size_t n = model.size();
  Eigen::Matrix3Xd m(3, n), d(3, n);
  for (std::size_t i = 0; i < n; ++i) {
    m.col(i) << model[i][0], model[i][1], model[i][2];
    d.col(i) << data[i][0], data[i][1], data[i][2];
  }
  const Eigen::Vector3d mMean = m.rowwise().mean(), dMean = d.rowwise().mean();
  const Eigen::Matrix3Xd mc = m.colwise() - mMean, dc = d.colwise() - dMean;
  const Eigen::Matrix3d w = mc * dc.transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(w, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d s = Eigen::Matrix3d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) s(2, 2) = -1;
  const Eigen::Matrix3d rot = svd.matrixV() * s * svd.matrixU().transpose();
  const Eigen::Vector3d trans = dMean - rot * mMean;

  AteResult r;
  r.pairs = n;
  std::vector<double> err(n);
  double sum = 0, sumSq = 0;
  for (std::size_t i = 0; i < n; ++i) {
    err[i] = (rot * m.col(i) + trans - d.col(i)).norm();
    sum += err[i];
    sumSq += err[i] * err[i];
  }
  r.rmse = std::sqrt(sumSq / n);
  r.mean = sum / n;
  r.std = std::sqrt(std::max(0.0, sumSq / n - r.mean * r.mean));
  std::vector<double> sorted = err;
  std::sort(sorted.begin(), sorted.end());
  r.min = sorted.front();
  r.max = sorted.back();
  // numpy.median: mean of the two middle values for an even count.
  r.median = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r.rotation[i * 3 + j] = rot(i, j);
    r.translation[i] = trans(i);
  }
  return r;
}

AteResult absoluteTrajectoryError(const std::vector<StampedPose>& groundTruth,
                                  const std::vector<StampedPose>& estimate, double offset,
                                  double maxDifference, double scale) {
  const auto matches = associate(groundTruth, estimate, offset, maxDifference);
  if (matches.size() < 2) {
    throw std::runtime_error(
        "ATE: fewer than 2 timestamp matches between ground truth and estimate (check --offset "
        "and --max-diff)");
  }
  std::vector<std::array<double, 3>> model, data;
  for (auto [a, b] : matches) {
    const auto& e = estimate[b].t;
    model.push_back({e[0] * scale, e[1] * scale, e[2] * scale});
    data.push_back(groundTruth[a].t);
  }
  return alignAndMeasure(model, data);
}

std::array<double, 4> quaternionFromRotation(const std::array<double, 9>& m) {
  // Shepperd's method: pick the largest diagonal combination for stability.
  const double tr = m[0] + m[4] + m[8];
  double qx, qy, qz, qw;
  if (tr > 0) {
    const double s = std::sqrt(tr + 1.0) * 2;
    qw = 0.25 * s;
    qx = (m[7] - m[5]) / s;
    qy = (m[2] - m[6]) / s;
    qz = (m[3] - m[1]) / s;
  } else if (m[0] > m[4] && m[0] > m[8]) {
    const double s = std::sqrt(1.0 + m[0] - m[4] - m[8]) * 2;
    qw = (m[7] - m[5]) / s;
    qx = 0.25 * s;
    qy = (m[1] + m[3]) / s;
    qz = (m[2] + m[6]) / s;
  } else if (m[4] > m[8]) {
    const double s = std::sqrt(1.0 + m[4] - m[0] - m[8]) * 2;
    qw = (m[2] - m[6]) / s;
    qx = (m[1] + m[3]) / s;
    qy = 0.25 * s;
    qz = (m[5] + m[7]) / s;
  } else {
    const double s = std::sqrt(1.0 + m[8] - m[0] - m[4]) * 2;
    qw = (m[3] - m[1]) / s;
    qx = (m[2] + m[6]) / s;
    qy = (m[5] + m[7]) / s;
    qz = 0.25 * s;
  }
  const double n = std::sqrt(qx * qx + qy * qy + qz * qz + qw * qw);
  if (qw < 0) return {-qx / n, -qy / n, -qz / n, -qw / n};
  return {qx / n, qy / n, qz / n, qw / n};
}

namespace {
Eigen::Matrix3d rotationMatrix(const StampedPose& p) {
  Eigen::Quaterniond q(p.q[3], p.q[0], p.q[1], p.q[2]);
  if (q.norm() == 0) return Eigen::Matrix3d::Identity();
  return q.normalized().toRotationMatrix();
}
}  // namespace

std::array<double, 9> rotationOf(const StampedPose& pose) {
  const Eigen::Matrix3d r = rotationMatrix(pose);
  return {r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2)};
}

UnalignedError unalignedError(const std::vector<StampedPose>& groundTruth,
                              const std::vector<StampedPose>& estimate, double maxDifference) {
  const auto matches = associate(groundTruth, estimate, 0.0, maxDifference);
  UnalignedError r;
  if (matches.empty()) return r;
  const auto& g0 = groundTruth[matches.front().first];
  const auto& e0 = estimate[matches.front().second];
  const Eigen::Matrix3d gR0t = rotationMatrix(g0).transpose(),
                        eR0t = rotationMatrix(e0).transpose();
  const Eigen::Vector3d gT0(g0.t[0], g0.t[1], g0.t[2]), eT0(e0.t[0], e0.t[1], e0.t[2]);
  double sum = 0;
  for (auto [a, b] : matches) {
    const auto& g = groundTruth[a].t;
    const auto& e = estimate[b].t;
    const Eigen::Vector3d gRel = gR0t * (Eigen::Vector3d(g[0], g[1], g[2]) - gT0);
    const Eigen::Vector3d eRel = eR0t * (Eigen::Vector3d(e[0], e[1], e[2]) - eT0);
    const double err = (gRel - eRel).norm();
    sum += err;
    r.max = std::max(r.max, err);
  }
  r.pairs = matches.size();
  r.mean = sum / matches.size();
  return r;
}

}  // namespace kfusion
