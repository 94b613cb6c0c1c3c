!> Point functions of the damage models: the load of the flaws, their activation, the growth
!! rate of eq. 21 and its cap, and the reduction factors of the coupling to the stress.
!!
!! Wingate et al. (1997), "The Fracture Model": a flaw activates when the maximum principal
!! stress exceeds its threshold, and the damage grows as
!!   d(D^(1/3))/dt = n C_g / R_s,   C_g = f c,   R_s = (m/rho)^(1/d) (or h, or 2 h)   (eq. 21)
!! with n the number of active flaws (or, Spheral's choice, their fraction of the stored
!! ones), capped at D <= n_active/n_stored (Benz & Asphaug 1995 as miluphcuda limits it).
!! Units: stresses [Mbar], speeds [cm/us], lengths [cm], rates [1/us].
module damage_point
 use sph_kinds, only: dp
 use sph_codes, only: damage_multiplier_fraction, damage_length_h, damage_length_support, &
                      damage_coupling_deviator, damage_coupling_randles
 implicit none
 private
 public :: max_principal, normal_stress, flaws_below, damage_growth, damage_top, &
           tension_factor, yield_factor

contains

 !> Largest eigenvalue [Mbar] of the stress -p I + S (S a Voigt deviator, p the pressure).
 !! The eigenvalues of S by the trigonometric solution of the characteristic cubic (Smith 1961,
 !! Commun. ACM 4, 168), shifted by -p: no cancellation between p and S.
 pure real(dp) function max_principal(sv, p)
  real(dp), intent(in) :: sv(6)       !< deviator S (xx, yy, zz, xy, yz, xz) [Mbar]
  real(dp), intent(in) :: p           !< pressure [Mbar]
  real(dp) :: q, off, d1, d2, d3, scale, b11, b22, b33, r, phi
  real(dp), parameter :: third = 1.0_dp/3.0_dp, pi = 3.14159265358979323846_dp
  off = sv(4)*sv(4) + sv(5)*sv(5) + sv(6)*sv(6)
  q = (sv(1) + sv(2) + sv(3))*third
  if (off <= 0.0_dp) then
   max_principal = max(sv(1), sv(2), sv(3)) - p
   return
  endif
  d1 = sv(1) - q
  d2 = sv(2) - q
  d3 = sv(3) - q
  scale = sqrt((d1*d1 + d2*d2 + d3*d3 + 2.0_dp*off)/6.0_dp)
  b11 = d1/scale
  b22 = d2/scale
  b33 = d3/scale
  ! r = det(B)/2 for B = (S - q I)/scale
  r = 0.5_dp*(b11*(b22*b33 - (sv(5)/scale)**2) - (sv(4)/scale)*((sv(4)/scale)*b33 &
      - (sv(5)/scale)*(sv(6)/scale)) + (sv(6)/scale)*((sv(4)/scale)*(sv(5)/scale) &
      - b22*(sv(6)/scale)))
  phi = acos(min(max(r, -1.0_dp), 1.0_dp))*third
  max_principal = q + 2.0_dp*scale*cos(phi) - p
 end function max_principal

 !> Normal stress n . (-p I + S) . n [Mbar] along the unit vector n.
 pure real(dp) function normal_stress(sv, p, n)
  real(dp), intent(in) :: sv(6), p, n(3)
  normal_stress = sv(1)*n(1)*n(1) + sv(2)*n(2)*n(2) + sv(3)*n(3)*n(3) &
                  + 2.0_dp*(sv(4)*n(1)*n(2) + sv(5)*n(2)*n(3) + sv(6)*n(1)*n(3)) - p
 end function normal_stress

 !> Number of ascending thresholds strictly below the load (the active flaws).
 pure integer function flaws_below(thresholds, load)
  real(dp), intent(in) :: thresholds(:)   !< ascending, in the units of the load
  real(dp), intent(in) :: load
  integer :: k
  flaws_below = 0
  do k = 1, size(thresholds)
   if (thresholds(k) >= load) return
   flaws_below = k
  enddo
 end function flaws_below

 !> Rate of D^(1/3) [1/us] (eq. 21): n C_g/R_s while a flaw is below the load, else 0 (the
 !! half kicks hold D^(1/3) at its cap, so that a constant rate integrates exactly).
 pure real(dp) function damage_growth(n_load, n_stored, multiplier, length, crack_speed, cs, &
                                      vol, h, ndim)
  integer, intent(in) :: n_load, n_stored  !< flaws below the load; flaws stored
  integer, intent(in) :: multiplier, length, ndim
  real(dp), intent(in) :: crack_speed      !< C_g/c
  real(dp), intent(in) :: cs, vol, h       !< sound speed [cm/us], m/rho [cm^d], h [cm]
  real(dp) :: n, rs
  damage_growth = 0.0_dp
  if (n_load <= 0 .or. n_stored <= 0) return
  n = real(n_load, dp)
  if (multiplier == damage_multiplier_fraction) n = n/n_stored
  select case (length)
  case (damage_length_h)
   rs = h
  case (damage_length_support)
   rs = 2.0_dp*h
  case default
   rs = vol**(1.0_dp/ndim)
  end select
  damage_growth = n*crack_speed*cs/rs
 end function damage_growth

 !> Cap of D^(1/3): (n_active/n_stored)^(1/3), 0 without stored flaws.
 pure real(dp) function damage_top(n_active, n_stored)
  integer, intent(in) :: n_active, n_stored
  damage_top = 0.0_dp
  if (n_stored <= 0 .or. n_active <= 0) return
  damage_top = 1.0_dp
  if (n_active < n_stored) damage_top = (real(n_active, dp)/n_stored)**(1.0_dp/3.0_dp)
 end function damage_top

 !> Factor on a tensile pressure (p < 0) of damage D: 1 - D (deviator coupling), 1 - D^2
 !! (Randles), else 1; compression is never reduced.
 pure real(dp) function tension_factor(coupling, d, p)
  integer, intent(in) :: coupling
  real(dp), intent(in) :: d, p
  tension_factor = 1.0_dp
  if (p >= 0.0_dp) return
  if (coupling == damage_coupling_deviator) tension_factor = 1.0_dp - d
  if (coupling == damage_coupling_randles) tension_factor = 1.0_dp - d*d
 end function tension_factor

 !> Factor on the yield stress of damage D: 1 - D (the paper's linear fall), 1 - D^2 in
 !! tension (Randles), 1 for the deviator coupling (which scales S in the forces instead).
 pure real(dp) function yield_factor(coupling, d, p)
  integer, intent(in) :: coupling
  real(dp), intent(in) :: d, p
  select case (coupling)
  case (damage_coupling_deviator)
   yield_factor = 1.0_dp
  case (damage_coupling_randles)
   yield_factor = 1.0_dp
   if (p < 0.0_dp) yield_factor = 1.0_dp - d*d
  case default
   yield_factor = 1.0_dp - d
  end select
 end function yield_factor

end module damage_point
