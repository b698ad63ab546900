#pragma once
// Constant matrices of the unit-duration Hermite piece, exact rationals generated once (with
// Python's fractions) from the definitions below. Library-internal.
//
// A piece of degree 2k-1 on normalised time s in [0, 1] is q(s) = sum_m c_m s^m; its
// Hermite data are y = (q(0), q'(0), .., q^(k-1)(0), q(1), .., q^(k-1)(1)). A piece of
// duration T with p(tau) = q(tau / T) has p^(r) = T^-r q^(r), so with y_e = T^r x_e:
//   int_0^T (p^(k))^2 dtau = T^(1-2k) y^T H y,   coefficient of tau^m = T^-m (N y)_m.
namespace flatflight::trajectory::detail {

template <int K>
struct Tables;
template <>
struct Tables<2> {
  // [H]_ef: cost of a unit-duration piece, int_0^1 (q^(k))^2 = y^T H y, y = (q^(r)(0), q^(r)(1)).
  static constexpr double H[4][4] = {{12.0, 6.0, -12.0, 6.0},
                                     {6.0, 4.0, -6.0, 2.0},
                                     {-12.0, -6.0, 12.0, -6.0},
                                     {6.0, 2.0, -6.0, 4.0}};
  // [N]_me: normalised monomial coefficient c_m = sum_e N_me y_e (Hermite inverse).
  static constexpr double N[4][4] = {
      {1.0, 0.0, 0.0, 0.0}, {0.0, 1.0, 0.0, 0.0}, {-3.0, -2.0, 3.0, -1.0}, {2.0, 1.0, -2.0, 1.0}};
  // [A]_le: shifted-Legendre coefficient l of q^(k); int_0^1 (q^(k))^2 = sum_l (A y)_l^2 / (2l +
  // 1).
  static constexpr double A[2][4] = {{0.0, -1.0, 0.0, 1.0}, {6.0, 3.0, -6.0, 3.0}};
  // [B]_lp: shifted-Legendre coefficient l of the monomial s^p (p < k).
  static constexpr double B[2][2] = {{1.0, 1.0 / 2.0}, {0.0, 1.0 / 2.0}};
};
template <>
struct Tables<3> {
  // [H]_ef: cost of a unit-duration piece, int_0^1 (q^(k))^2 = y^T H y, y = (q^(r)(0), q^(r)(1)).
  static constexpr double H[6][6] = {
      {720.0, 360.0, 60.0, -720.0, 360.0, -60.0}, {360.0, 192.0, 36.0, -360.0, 168.0, -24.0},
      {60.0, 36.0, 9.0, -60.0, 24.0, -3.0},       {-720.0, -360.0, -60.0, 720.0, -360.0, 60.0},
      {360.0, 168.0, 24.0, -360.0, 192.0, -36.0}, {-60.0, -24.0, -3.0, 60.0, -36.0, 9.0}};
  // [N]_me: normalised monomial coefficient c_m = sum_e N_me y_e (Hermite inverse).
  static constexpr double N[6][6] = {
      {1.0, 0.0, 0.0, 0.0, 0.0, 0.0},           {0.0, 1.0, 0.0, 0.0, 0.0, 0.0},
      {0.0, 0.0, 1.0 / 2.0, 0.0, 0.0, 0.0},     {-10.0, -6.0, -3.0 / 2.0, 10.0, -4.0, 1.0 / 2.0},
      {15.0, 8.0, 3.0 / 2.0, -15.0, 7.0, -1.0}, {-6.0, -3.0, -1.0 / 2.0, 6.0, -3.0, 1.0 / 2.0}};
  // [A]_le: shifted-Legendre coefficient l of q^(k); int_0^1 (q^(k))^2 = sum_l (A y)_l^2 / (2l +
  // 1).
  static constexpr double A[3][6] = {{0.0, 0.0, -1.0, 0.0, 0.0, 1.0},
                                     {0.0, 6.0, 3.0, 0.0, -6.0, 3.0},
                                     {-60.0, -30.0, -5.0, 60.0, -30.0, 5.0}};
  // [B]_lp: shifted-Legendre coefficient l of the monomial s^p (p < k).
  static constexpr double B[3][3] = {
      {1.0, 1.0 / 2.0, 1.0 / 3.0}, {0.0, 1.0 / 2.0, 1.0 / 2.0}, {0.0, 0.0, 1.0 / 6.0}};
};
template <>
struct Tables<4> {
  // [H]_ef: cost of a unit-duration piece, int_0^1 (q^(k))^2 = y^T H y, y = (q^(r)(0), q^(r)(1)).
  static constexpr double H[8][8] = {
      {100800.0, 50400.0, 10080.0, 840.0, -100800.0, 50400.0, -10080.0, 840.0},
      {50400.0, 25920.0, 5400.0, 480.0, -50400.0, 24480.0, -4680.0, 360.0},
      {10080.0, 5400.0, 1200.0, 120.0, -10080.0, 4680.0, -840.0, 60.0},
      {840.0, 480.0, 120.0, 16.0, -840.0, 360.0, -60.0, 4.0},
      {-100800.0, -50400.0, -10080.0, -840.0, 100800.0, -50400.0, 10080.0, -840.0},
      {50400.0, 24480.0, 4680.0, 360.0, -50400.0, 25920.0, -5400.0, 480.0},
      {-10080.0, -4680.0, -840.0, -60.0, 10080.0, -5400.0, 1200.0, -120.0},
      {840.0, 360.0, 60.0, 4.0, -840.0, 480.0, -120.0, 16.0}};
  // [N]_me: normalised monomial coefficient c_m = sum_e N_me y_e (Hermite inverse).
  static constexpr double N[8][8] = {
      {1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
      {0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
      {0.0, 0.0, 1.0 / 2.0, 0.0, 0.0, 0.0, 0.0, 0.0},
      {0.0, 0.0, 0.0, 1.0 / 6.0, 0.0, 0.0, 0.0, 0.0},
      {-35.0, -20.0, -5.0, -2.0 / 3.0, 35.0, -15.0, 5.0 / 2.0, -1.0 / 6.0},
      {84.0, 45.0, 10.0, 1.0, -84.0, 39.0, -7.0, 1.0 / 2.0},
      {-70.0, -36.0, -15.0 / 2.0, -2.0 / 3.0, 70.0, -34.0, 13.0 / 2.0, -1.0 / 2.0},
      {20.0, 10.0, 2.0, 1.0 / 6.0, -20.0, 10.0, -2.0, 1.0 / 6.0}};
  // [A]_le: shifted-Legendre coefficient l of q^(k); int_0^1 (q^(k))^2 = sum_l (A y)_l^2 / (2l +
  // 1).
  static constexpr double A[4][8] = {{0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0},
                                     {0.0, 0.0, 6.0, 3.0, 0.0, 0.0, -6.0, 3.0},
                                     {0.0, -60.0, -30.0, -5.0, 0.0, 60.0, -30.0, 5.0},
                                     {840.0, 420.0, 84.0, 7.0, -840.0, 420.0, -84.0, 7.0}};
  // [B]_lp: shifted-Legendre coefficient l of the monomial s^p (p < k).
  static constexpr double B[4][4] = {{1.0, 1.0 / 2.0, 1.0 / 3.0, 1.0 / 4.0},
                                     {0.0, 1.0 / 2.0, 1.0 / 2.0, 9.0 / 20.0},
                                     {0.0, 0.0, 1.0 / 6.0, 1.0 / 4.0},
                                     {0.0, 0.0, 0.0, 1.0 / 20.0}};
};

}  // namespace flatflight::trajectory::detail
