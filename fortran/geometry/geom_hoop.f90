!> Curvilinear geometries (1D cylindrical, 1D spherical, 2D axisymmetric RZ): the weighted
!! masses of the pair sums and the hoop terms, after the area-weighted RZ SPH of Spheral (Owen,
!! LLNL; docs/geometry.md).
!!
!! A particle is a ring (cylindrical: RZ, 1D cylindrical) or a spherical shell of mass m at the
!! radius r = x(ndim) (x is the axial coordinate z in RZ).  The pair passes run in the plane of
!! the coordinates with the masses m' = m / w(r), w = 2 pi r or 4 pi r^2 (weighted_masses), so
!! that sum_j m'_j W_ij is the density and the sums approximate the plane operators: (1/rho)
!! div sigma, div v and L restricted to the coordinates.  The hoop terms complete them in
!! cylindrical or spherical coordinates (hoop_terms), with nu hoop directions (1: theta; 2:
!! theta and phi), whose axes in the state's tensors are ndim+1 .. ndim+nu (the third Voigt
!! axis is theta in RZ, the second (and third) in 1D):
!!   L_hh    += v_r / r                         (strain rate, eq. 11, and so dS/dt, eq. 12)
!!   div v   += nu v_r / r,   drho/dt -= rho nu v_r / r          (eq. 1)
!!   a_r     += sum_h (S_rr - S_hh) / (rho r),  a_z += S_rz / (rho r) (RZ)        (eq. 8)
!!   de/dt   += sum_h (S_hh - P) / rho  v_r / r                                   (eq. 10)
!! (the pressure has no hoop force: sigma_rr - sigma_hh = S_rr - S_hh).  1/r is taken as
!! 1/max(r, h/4) (Spheral regularises it at a quarter of the radial smoothing scale), which
!! leaves the lattice rows at r >= dx/2 untouched.  The axis vote keeps a particle from moving
!! more than cfl of its distance to the axis in one step.
module geom_hoop
 use sph_kinds, only: dp, pi, min_parallel
 use sph_codes, only: geometry_cartesian, geometry_cylindrical, geometry_spherical
 implicit none
 private
 public :: weighted_masses, areal_mass, hoop_terms, axis_timestep

contains

 !> m' = m / w(r) [g per unit w] of a particle at x [cm] (m itself in a Cartesian geometry).
 pure real(dp) function areal_mass(geometry, ndim, m, x)
  integer, intent(in) :: geometry, ndim
  real(dp), intent(in) :: m, x(3)    !< mass [g], position [cm]
  real(dp) :: r
  r = abs(x(ndim))
  select case (geometry)
  case (geometry_cylindrical)
   areal_mass = m/(2.0_dp*pi*r)
  case (geometry_spherical)
   areal_mass = m/(4.0_dp*pi*r*r)
  case default
   areal_mass = m
  end select
 end function areal_mass

 !> The masses of the pair sums, mw = m / w(r) (mw = m in a Cartesian geometry).
 subroutine weighted_masses(geometry, ndim, n, x, m, mw)
  integer, intent(in) :: geometry, ndim, n
  real(dp), intent(in) :: x(3,n), m(n)
  real(dp), intent(out) :: mw(n)
  integer :: i
  if (geometry == geometry_cartesian) then
   mw = m
   return
  endif
  !$omp parallel do default(none) schedule(static) if(n >= min_parallel) &
  !$omp shared(geometry, ndim, n, x, m, mw)
  do i = 1, n
   mw(i) = areal_mass(geometry, ndim, m(i), x(:,i))
  enddo
  !$omp end parallel do
 end subroutine weighted_masses

 !> The hoop terms of n particles added to the pair pass's rates (module header): velocity
 !! gradient gradv [1/us] (strength, ns = n), div v [1/us], drho/dt [g/cm^3/us], a [cm/us^2]
 !! and de/dt [cm^2/us^3].
 subroutine hoop_terms(geometry, ndim, n, ns, x, v, h, rho, p, s, divv, drhodt, a, dedt, gradv)
  integer, intent(in) :: geometry, ndim, n, ns
  real(dp), intent(in) :: x(3,n), v(3,n), h(n), rho(n), p(n)
  real(dp), intent(in) :: s(6,ns)              !< deviatoric stress [Mbar] (strength: ns = n)
  real(dp), intent(inout) :: divv(n), drhodt(n), a(3,n), dedt(n)
  real(dp), intent(inout) :: gradv(3,3,*)
  real(dp) :: rinv, rate, shoop
  integer :: i, k, nu, rad
  logical :: strength

  nu = merge(2, 1, geometry == geometry_spherical)
  rad = ndim
  strength = ns == n
  !$omp parallel do default(none) schedule(static) if(n >= min_parallel) &
  !$omp private(k, rinv, rate, shoop) &
  !$omp shared(n, ndim, nu, rad, strength, x, v, h, rho, p, s, divv, drhodt, a, dedt, gradv)
  do i = 1, n
   rinv = 1.0_dp/max(abs(x(rad,i)), 0.25_dp*h(i))
   rate = v(rad,i)*rinv                     ! v_r / r
   divv(i) = divv(i) + nu*rate
   drhodt(i) = drhodt(i) - rho(i)*nu*rate
   shoop = 0.0_dp
   if (strength) then
    do k = rad + 1, rad + nu
     gradv(k,k,i) = gradv(k,k,i) + rate
     shoop = shoop + s(k,i)
     a(rad,i) = a(rad,i) + (s(rad,i) - s(k,i))*rinv/rho(i)
    enddo
    if (ndim == 2) a(1,i) = a(1,i) + s(4,i)*rinv/rho(i)      ! S_zr, Voigt xy
   endif
   dedt(i) = dedt(i) + (shoop - nu*p(i))*rate/rho(i)
  enddo
  !$omp end parallel do
 end subroutine hoop_terms

 !> The axis vote [us]: the smallest r / |v_r| of the particles moving towards the axis.
 real(dp) function axis_timestep(ndim, n, x, v) result(dt)
  integer, intent(in) :: ndim, n
  real(dp), intent(in) :: x(3,n), v(3,n)
  integer :: i
  dt = huge(1.0_dp)
  !$omp parallel do default(none) schedule(static) reduction(min:dt) if(n >= min_parallel) &
  !$omp shared(ndim, n, x, v)
  do i = 1, n
   if (v(ndim,i)*x(ndim,i) < 0.0_dp) dt = min(dt, -x(ndim,i)/v(ndim,i))
  enddo
  !$omp end parallel do
 end function axis_timestep

end module geom_hoop
