!> The kernel of a pair (i, j) as the pair passes use it: h_ij = (h_i + h_j)/2 and, for
!! x_ij = x_i - x_j with |x_ij|^2 = r2 inside the support 2 h_ij,
!!   W_ij = sigma_d h_ij^-d f(q),  grad_i W_ij = sigma_d h_ij^-(d+1) f'(q) x_ij/r,  q = r/h_ij
!! (kernel_cubic's f, f' and sigma_d).  Every operand is symmetric in i and j and x_ji = -x_ij,
!! so W_ij = W_ji and grad_i W_ij = -grad_j W_ji bit for bit: pair terms built from them are
!! exactly antisymmetric and the sums conserve momentum and energy to round-off.
module pair_kernel
 use sph_kinds, only: dp
 use kernel_cubic, only: shape_f, shape_df, h_power
 implicit none
 private
 public :: pair_h, pair_gradient, pair_w

contains

 !> Symmetrised smoothing length h_ij = (h_i + h_j)/2 [cm].
 pure real(dp) function pair_h(hi, hj)
  real(dp), intent(in) :: hi, hj
  pair_h = 0.5_dp*(hi + hj)
 end function pair_h

 !> grad_i W_ij [cm^-(d+1)] of x_ij (r2 = |x_ij|^2 [cm^2]), with 1/h_ij, 1/r (0 at r = 0)
 !! and sigma_d h_ij^-d, which W_ij reuses.
 pure subroutine pair_gradient(dx, r2, hij, sigma, ndim, hinv, rinv, hd, gw)
  real(dp), intent(in) :: dx(3), r2, hij, sigma
  integer, intent(in) :: ndim
  real(dp), intent(out) :: hinv, rinv, hd, gw(3)
  hinv = 1.0_dp/hij
  rinv = 0.0_dp
  if (r2 > 0.0_dp) rinv = 1.0_dp/sqrt(r2)
  hd = sigma*h_power(hinv, ndim)
  gw = dx*(hd*hinv*shape_df(r2*rinv*hinv)*rinv)
 end subroutine pair_gradient

 !> W_ij [cm^-d] from r2 [cm^2], 1/h_ij and sigma_d h_ij^-d.
 pure real(dp) function pair_w(r2, hinv, hd)
  real(dp), intent(in) :: r2, hinv, hd
  pair_w = hd*shape_f(sqrt(r2)*hinv)
 end function pair_w

end module pair_kernel
