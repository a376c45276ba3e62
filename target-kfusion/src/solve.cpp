// The linear algebra of ICP that is not mutated: a 6x6 symmetric solve and the SE(3)
// exponential map, in double precision.
#include <cmath>

#include "kfusion/kernels.h"

namespace kfusion {

void solveNormalEquations(const float* sums, float x[6]) {
  // sums[1..6] = b = J^T e, sums[7..27] = upper triangle of C = J^T J, row by row.
  double C[6][6], b[6];
  int k = 7;
  for (int i = 0; i < 6; ++i) {
    b[i] = sums[1 + i];
    for (int j = i; j < 6; ++j) C[i][j] = C[j][i] = sums[k++];
  }
  // Eigen-decomposition by Jacobi rotations, then the pseudo-inverse with small eigenvalues
  // (relative 1e-6) dropped, as SLAMBench's SVD-based solve does for degenerate geometry.
  double V[6][6] = {};
  for (int i = 0; i < 6; ++i) V[i][i] = 1;
  for (int sweep = 0; sweep < 50; ++sweep) {
    double off = 0;
    for (int p = 0; p < 6; ++p)
      for (int q = p + 1; q < 6; ++q) off += C[p][q] * C[p][q];
    if (off < 1e-30) break;
    for (int p = 0; p < 6; ++p) {
      for (int q = p + 1; q < 6; ++q) {
        if (std::fabs(C[p][q]) < 1e-300) continue;
        const double theta = (C[q][q] - C[p][p]) / (2 * C[p][q]);
        const double t = (theta >= 0 ? 1 : -1) / (std::fabs(theta) + std::sqrt(theta * theta + 1));
        const double c = 1 / std::sqrt(t * t + 1), s = t * c;
        for (int r = 0; r < 6; ++r) {
          const double crp = C[r][p], crq = C[r][q];
          C[r][p] = c * crp - s * crq;
          C[r][q] = s * crp + c * crq;
        }
        for (int r = 0; r < 6; ++r) {
          const double cpr = C[p][r], cqr = C[q][r];
          C[p][r] = c * cpr - s * cqr;
          C[q][r] = s * cpr + c * cqr;
        }
        for (int r = 0; r < 6; ++r) {
          const double vrp = V[r][p], vrq = V[r][q];
          V[r][p] = c * vrp - s * vrq;
          V[r][q] = s * vrp + c * vrq;
        }
      }
    }
  }
  double maxEig = 0;
  for (int i = 0; i < 6; ++i) maxEig = std::fmax(maxEig, std::fabs(C[i][i]));
  double result[6] = {};
  for (int i = 0; i < 6; ++i) {
    const double lambda = C[i][i];
    if (maxEig == 0 || std::fabs(lambda) < 1e-6 * maxEig) continue;
    double proj = 0;
    for (int r = 0; r < 6; ++r) proj += V[r][i] * b[r];
    for (int r = 0; r < 6; ++r) result[r] += V[r][i] * proj / lambda;
  }
  for (int i = 0; i < 6; ++i) x[i] = static_cast<float>(result[i]);
}

Matrix4 exponentialMap(const float x[6]) {
  const double v[3] = {x[0], x[1], x[2]}, w[3] = {x[3], x[4], x[5]};
  const double theta2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
  const double theta = std::sqrt(theta2);
  double A, B, Cc;  // R = I + A W + B W^2, V = I + B W + Cc W^2
  if (theta < 1e-8) {
    A = 1 - theta2 / 6;
    B = 0.5 - theta2 / 24;
    Cc = 1.0 / 6 - theta2 / 120;
  } else {
    A = std::sin(theta) / theta;
    B = (1 - std::cos(theta)) / theta2;
    Cc = (1 - A) / theta2;
  }
  const double W[3][3] = {{0, -w[2], w[1]}, {w[2], 0, -w[0]}, {-w[1], w[0], 0}};
  double W2[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      W2[i][j] = 0;
      for (int k = 0; k < 3; ++k) W2[i][j] += W[i][k] * W[k][j];
    }
  Matrix4 m = identity4();
  for (int i = 0; i < 3; ++i) {
    float* row = &m.data[i].x;
    double t = 0;
    for (int j = 0; j < 3; ++j) {
      const double id = i == j ? 1.0 : 0.0;
      row[j] = static_cast<float>(id + A * W[i][j] + B * W2[i][j]);
      t += (id + B * W[i][j] + Cc * W2[i][j]) * v[j];
    }
    row[3] = static_cast<float>(t);
  }
  return m;
}

}  // namespace kfusion
