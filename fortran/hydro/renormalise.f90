!> Renormalised (corrected) kernel gradients, Randles & Libersky (1996),
!! "Smoothed particle hydrodynamics: some recent improvements and
!! applications", Comput. Methods Appl. Mech. Engrg. 139, 375, section 3.
!!
!! The correction matrix of particle i (dimensionless),
!!   B_i = G_i^(-1),   G_i^(bc) = -sum_j V_j dW_ij/dx_i^b (x_i - x_j)^c,
!! with the particle volumes V_j = m_j/rho_j [cm^ndim], makes the corrected
!! difference gradient
!!   grad f_i = sum_j V_j (f_j - f_i) B_i grad_i W_ij
!! exact for every linear field f, at free surfaces too, since for
!! f = c . x the sum is B_i G_i c = c.  Only the leading ndim x ndim block
!! of G is inverted (unused coordinates are zero: their rows and columns of
!! B are those of the identity), so one routine serves 1, 2 and 3 dimensions.
!!
!! Fallback: B_i = I (the standard SPH gradient) when particle i has fewer
!! than ndim neighbours inside the support (they cannot span the space), or when G_i is nearly
!! singular, |det G| < det_tol (||G||_F / sqrt(ndim))^ndim with
!! det_tol = 1e-6 (the determinant relative to that of a scaled identity of
!! the same size; an interior particle of a regular lattice has G ~ I), or
!! when its condition number ||G||_F ||G^-1||_F / ndim exceeds cond_max = 20
!! (a surface particle has ~2; the guard keeps a few nearly collinear
!! neighbours, e.g. where two bodies first touch, from amplifying gradients).
!!
!! Free-surface weight (stress-difference method, pass2_stress_difference): w(d) of the
!! kernel deficit d = h_i |B_i D_i|, D_i = sum_j V_j grad_i W_ij, a smooth
!! step from 0 (d <= surface_lo = 0.4) to 1 (d >= surface_hi = 0.6).  Measured
!! (cubic spline, h = 1.3 dx): d = 0 in a lattice interior, <= 0.35 in the
!! interior of +-20% jittered lattices, 0.1 on the second layer of a lattice
!! surface, 0.67 .. 1.2 on the outer layer, in 1, 2 and 3 dimensions.
module sph_renormalise
 use sph_kinds, only: dp
 implicit none
 private
 public :: correction_matrix, apply_correction, surface_weight

 real(dp), parameter, public :: det_tol = 1.0e-6_dp   !< relative determinant guard
 real(dp), parameter, public :: cond_max = 20.0_dp    !< condition-number guard
 real(dp), parameter, public :: surface_lo = 0.4_dp   !< kernel deficit below which w = 0 (interior)
 real(dp), parameter, public :: surface_hi = 0.6_dp   !< kernel deficit above which w = 1 (surface)

contains

 !> Correction matrix B = G^(-1) of the leading ndim x ndim block (Randles & Libersky 1996), or I.
 pure function correction_matrix(g, ndim, nneigh) result(b)
  real(dp), intent(in) :: g(3,3)      !< G_i, the moment sum above
  integer, intent(in) :: ndim, nneigh !< dimensions; neighbours inside the support
  real(dp) :: b(3,3)
  real(dp) :: det, scale
  integer :: a

  b = 0.0_dp
  do a = 1, 3
   b(a,a) = 1.0_dp
  enddo
  if (nneigh < ndim) return
  scale = (sqrt(sum(g(1:ndim,1:ndim)**2)/ndim))**ndim
  select case (ndim)
  case (1)
   det = g(1,1)
  case (2)
   det = g(1,1)*g(2,2) - g(1,2)*g(2,1)
  case default
   det = g(1,1)*(g(2,2)*g(3,3) - g(2,3)*g(3,2)) - g(1,2)*(g(2,1)*g(3,3) - g(2,3)*g(3,1)) &
         + g(1,3)*(g(2,1)*g(3,2) - g(2,2)*g(3,1))
  end select
  if (.not. (abs(det) >= det_tol*scale) .or. scale <= 0.0_dp) return
  select case (ndim)
  case (1)
   b(1,1) = 1.0_dp/det
  case (2)
   b(1,1) = g(2,2)/det
   b(1,2) = -g(1,2)/det
   b(2,1) = -g(2,1)/det
   b(2,2) = g(1,1)/det
  case default
   b(1,1) = (g(2,2)*g(3,3) - g(2,3)*g(3,2))/det
   b(1,2) = (g(1,3)*g(3,2) - g(1,2)*g(3,3))/det
   b(1,3) = (g(1,2)*g(2,3) - g(1,3)*g(2,2))/det
   b(2,1) = (g(2,3)*g(3,1) - g(2,1)*g(3,3))/det
   b(2,2) = (g(1,1)*g(3,3) - g(1,3)*g(3,1))/det
   b(2,3) = (g(1,3)*g(2,1) - g(1,1)*g(2,3))/det
   b(3,1) = (g(2,1)*g(3,2) - g(2,2)*g(3,1))/det
   b(3,2) = (g(1,2)*g(3,1) - g(1,1)*g(3,2))/det
   b(3,3) = (g(1,1)*g(2,2) - g(1,2)*g(2,1))/det
  end select
  ! Condition guard: ||G|| ||G^-1|| (Frobenius, over ndim) above cond_max.
  if (sqrt(sum(g(1:ndim,1:ndim)**2)*sum(b(1:ndim,1:ndim)**2))/ndim > cond_max) then
   b = 0.0_dp
   do a = 1, 3
    b(a,a) = 1.0_dp
   enddo
  endif
 end function correction_matrix

 !> Free-surface weight w(d) in [0, 1] of the kernel deficit d = h_i |B_i D_i| (smooth step).
 !! D_i = sum_j V_j grad_i W_ij vanishes in a complete kernel; d is ~0 in a
 !! lattice interior (<= 0.35 in the +-20% jittered test blocks) and 0.67 .. 1.2 on the
 !! outermost layer of a free surface.  w = 0 for d <= surface_lo, 1 for
 !! d >= surface_hi, 3t^2 - 2t^3 in between (t the position in the ramp).
 pure elemental function surface_weight(d) result(w)
  real(dp), intent(in) :: d
  real(dp) :: w, t
  t = min(1.0_dp, max(0.0_dp, (d - surface_lo)/(surface_hi - surface_lo)))
  w = t*t*(3.0_dp - 2.0_dp*t)
 end function surface_weight

 !> Corrected gradient sum gc(a,:) = B gs(a,:) of a raw sum gs(a,c) = sum_j w_j df^a dW/dx^c.
 pure function apply_correction(gs, b) result(gc)
  real(dp), intent(in) :: gs(3,3), b(3,3)
  real(dp) :: gc(3,3)
  gc = matmul(gs, transpose(b))
 end function apply_correction

end module sph_renormalise
