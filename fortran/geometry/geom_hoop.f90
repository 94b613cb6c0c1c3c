!> Curvilinear geometries (1D cylindrical, 1D spherical, 2D axisymmetric RZ): the weighted
!! masses of the pair sums and the hoop terms, after the area-weighted RZ SPH of Spheral (Owen,
!! LLNL; docs/geometry.md).
!!
!! A particle is a ring (cylindrical: RZ, 1D cylindrical) or a spherical shell of mass m at the
!! radius r = x(ndim) (x is the axial coordinate z in RZ), the solid swept by its cell
!! [r - dr/2, r + dr/2] of width dr = h / eta, clipped at the axis.  The pair passes run in the
!! plane of the coordinates with the masses m' = m / w (weighted_masses), w the volume of the
!! swept cell over dr:
!!   ring   w = 2 pi r                     (r >= dr/2),   pi (r + dr/2)^2 / dr    (r < dr/2)
!!   shell  w = 4 pi (r^2 + dr^2/12)       (r >= dr/2),   4/3 pi (r + dr/2)^3 / dr (r < dr/2)
!! (a cell that reaches the axis sweeps a rod or a ball), so that sum_j m'_j W_ij is the density
!! and the sums approximate the plane operators: (1/rho) div sigma, div v and L restricted to the
!! coordinates.  The hoop terms complete them in cylindrical or spherical coordinates
!! (hoop_terms), with nu hoop directions (1: theta; 2: theta and phi), whose axes in the
!! state's tensors are ndim+1 .. ndim+nu (the third Voigt axis is theta in RZ, the second (and
!! third) in 1D):
!!   L_hh    += v_r / r                         (strain rate, eq. 11, and so dS/dt, eq. 12)
!!   div v   += nu v_r / r,   drho/dt -= rho nu v_r / r          (eq. 1)
!!   a_r     += sum_h (S_rr - S_hh) / (rho r),  a_z += S_rz / (rho r) (RZ)        (eq. 8)
!!   de/dt   += sum_h (S_hh - P) / rho  v_r / r                                   (eq. 10)
!! (the pressure has no hoop force: sigma_rr - sigma_hh = S_rr - S_hh).  The heating is made
!! compatible with the pair forces, so that the total energy sum_i m_i (e_i + v_i^2/2) is
!! conserved exactly in the semi-discrete equations.  The viscous pair term is weighted by
!! (w_i + w_j)/(2 w_i) (pass 2), which makes it conserve the true momentum and energy by
!! itself.  The pressure and stress pair terms conserve the areal energy sum_i m'_i (...); of
!! the physical work of pair (i, j), sum over both of w m' (v . a + de/dt), what the weights
!! leave over is (w_i - w_j) m'_i m'_j [v_i . X_j + v_j . X_i] with X_k = (sigma_k/rho_k^2) .
!! grad_i W_ij: particle i takes the part done at its own velocity, -(w_i - w_j)/w_i m'_j
!! v_i . X_j, as heat (pair_hoop_heat), j the other, and each the work of its hoop forces,
!! -v . a^hoop (hoop_terms).  To leading order i's part is
!! sum_h sigma_hh v_r / (rho r), the heating above (docs/geometry.md), taken where the motion is:
!! splitting the pair's heat any other way heats gas that has stopped (a Noh plateau 14% low).
!! The hoop rate v_r / r
!! is the rate (1/nu) d ln w / dt at which the particle's own weight changes as it moves, the
!! rate the summation density sees through m' = m / w: v_r / r for a ring away from the axis,
!! v_r r / (r^2 + dr^2/12) for a shell, 2 v_r / (r + dr/2) and 3/2 v_r / (r + dr/2) within half
!! a cell of the axis.  With the bare w = 2 pi r or 4 pi r^2 and v_r / r the innermost ring or
!! shell of an implosion weighs and heats without bound as it nears the axis: a particle and its
!! own mirror image repel each other less as they approach once they are closer than 2 h / 3
!! (the kernel gradient vanishes at zero distance), so it sinks, and it blows the centre apart.
!! In the hoop stresses 1/r is 1/max(r, dr/2), exact on the lattice (whose first row lies at
!! dr/2).  The hoop vote keeps every particle's weight from changing by more than cfl of itself
!! in one step, dt <= 1 / |nu v_r / r|.
module geom_hoop
 use sph_kinds, only: dp, pi, min_parallel
 use sph_codes, only: geometry_cartesian, geometry_cylindrical, geometry_spherical
 implicit none
 private
 public :: weighted_masses, areal_mass, hoop_terms, hoop_timestep, pair_hoop_heat

contains

 !> w of a particle at x [cm] with smoothing length h [cm] (module header; 1 in a Cartesian
 !! geometry) [cm, cm^2 for a shell].
 pure real(dp) function ring_weight(geometry, ndim, eta, x, h)
  integer, intent(in) :: geometry, ndim
  real(dp), intent(in) :: eta, x(3), h   !< h / dx [1], position [cm], smoothing length [cm]
  real(dp) :: r, dr
  r = abs(x(ndim))
  dr = h/eta
  select case (geometry)
  case (geometry_cylindrical)
   if (r >= 0.5_dp*dr) then
    ring_weight = 2.0_dp*pi*r
   else
    ring_weight = pi*(r + 0.5_dp*dr)**2/dr
   endif
  case (geometry_spherical)
   if (r >= 0.5_dp*dr) then
    ring_weight = 4.0_dp*pi*(r*r + dr*dr/12.0_dp)
   else
    ring_weight = (4.0_dp/3.0_dp)*pi*(r + 0.5_dp*dr)**3/dr
   endif
  case default
   ring_weight = 1.0_dp
  end select
 end function ring_weight

 !> m' = m / w [g per unit w] of a particle of mass m [g] (ring_weight's arguments).
 pure real(dp) function areal_mass(geometry, ndim, eta, m, x, h)
  integer, intent(in) :: geometry, ndim
  real(dp), intent(in) :: eta, m, x(3), h
  if (geometry == geometry_cartesian) then
   areal_mass = m
  else
   areal_mass = m/ring_weight(geometry, ndim, eta, x, h)
  endif
 end function areal_mass

 !> The masses of the pair sums, mw = m / w, and the weights w (mw = m, w = 1 in a Cartesian
 !! geometry).
 subroutine weighted_masses(geometry, ndim, eta, n, x, h, m, mw, w)
  integer, intent(in) :: geometry, ndim, n
  real(dp), intent(in) :: eta                 !< h / dx
  real(dp), intent(in) :: x(3,n), h(n), m(n)  !< positions [cm], smoothing lengths [cm], masses [g]
  real(dp), intent(out) :: mw(n), w(n)
  integer :: i
  if (geometry == geometry_cartesian) then
   mw = m
   w = 1.0_dp
   return
  endif
  !$omp parallel do default(none) schedule(static) if(n >= min_parallel) &
  !$omp shared(geometry, ndim, eta, n, x, h, m, mw, w)
  do i = 1, n
   w(i) = ring_weight(geometry, ndim, eta, x(:,i), h(i))
   mw(i) = m(i)/w(i)
  enddo
  !$omp end parallel do
 end subroutine weighted_masses

 !> The hoop heat [cm^2/us^3] particle i (weight wi) takes from pair (i, j) (weight wj), to
 !! be subtracted from its heating: (wi - wj)/wi times the work at i's velocity vi [cm/us] of
 !! the pair's j-side force per unit mass fj = m'_j (sigma_j/rho_j^2) . grad_i W_ij
 !! [cm/us^2] (module header).
 pure real(dp) function pair_hoop_heat(wi, wj, vi, fj)
  real(dp), intent(in) :: wi, wj, vi(3), fj(3)
  pair_hoop_heat = (wi - wj)/wi*(vi(1)*fj(1) + vi(2)*fj(2) + vi(3)*fj(3))
 end function pair_hoop_heat

 !> The hoop rate (1/nu) d ln w / dt [1/us] of a particle at x [cm] moving at v [cm/us]
 !! (module header).
 pure real(dp) function hoop_rate(geometry, ndim, eta, x, v, h)
  integer, intent(in) :: geometry, ndim
  real(dp), intent(in) :: eta, x(3), v(3), h   !< h / dx, position, velocity, smoothing length
  real(dp) :: r, dr, vr
  r = abs(x(ndim))
  vr = v(ndim)*sign(1.0_dp, x(ndim))
  dr = h/eta
  if (r < 0.5_dp*dr) then
   hoop_rate = merge(1.5_dp, 2.0_dp, geometry == geometry_spherical)*vr/(r + 0.5_dp*dr)
  elseif (geometry == geometry_spherical) then
   hoop_rate = vr*r/(r*r + dr*dr/12.0_dp)
  else
   hoop_rate = vr/r
  endif
 end function hoop_rate

 !> The hoop terms of n particles added to the pair pass's rates (module header): velocity
 !! gradient gradv [1/us] (strength, ns = n), div v [1/us], drho/dt [g/cm^3/us], the hoop
 !! forces a [cm/us^2] and the heating de/dt [cm^2/us^3] less their work (the rest of the hoop
 !! heating is pass 2's pair work share).
 subroutine hoop_terms(geometry, ndim, eta, n, ns, x, v, h, rho, s, divv, drhodt, a, dedt, gradv)
  integer, intent(in) :: geometry, ndim, n, ns
  real(dp), intent(in) :: eta                  !< h / dx
  real(dp), intent(in) :: x(3,n), v(3,n), h(n), rho(n)
  real(dp), intent(in) :: s(6,ns)              !< deviatoric stress [Mbar] (strength: ns = n)
  real(dp), intent(inout) :: divv(n), drhodt(n), a(3,n), dedt(n)
  real(dp), intent(inout) :: gradv(3,3,*)
  real(dp) :: rinv, rate, force(3)
  integer :: i, k, nu, rad
  logical :: strength

  nu = merge(2, 1, geometry == geometry_spherical)
  rad = ndim
  strength = ns == n
  !$omp parallel do default(none) schedule(static) if(n >= min_parallel) &
  !$omp private(k, rinv, rate, force) &
  !$omp shared(geometry, n, ndim, eta, nu, rad, strength, x, v, h, rho, s, divv, drhodt, a) &
  !$omp shared(dedt, gradv)
  do i = 1, n
   rate = hoop_rate(geometry, ndim, eta, x(:,i), v(:,i), h(i))
   divv(i) = divv(i) + nu*rate
   drhodt(i) = drhodt(i) - rho(i)*nu*rate
   if (.not. strength) cycle
   rinv = 1.0_dp/max(abs(x(rad,i)), 0.5_dp*h(i)/eta)
   force = 0.0_dp
   do k = rad + 1, rad + nu
    gradv(k,k,i) = gradv(k,k,i) + rate
    force(rad) = force(rad) + (s(rad,i) - s(k,i))*rinv/rho(i)
   enddo
   if (ndim == 2) force(1) = s(4,i)*rinv/rho(i)      ! S_zr, Voigt xy
   a(:,i) = a(:,i) + force
   dedt(i) = dedt(i) - (v(1,i)*force(1) + v(2,i)*force(2) + v(3,i)*force(3))
  enddo
  !$omp end parallel do
 end subroutine hoop_terms

 !> The hoop vote [us]: the smallest 1 / |nu v_r / r| (hoop_rate) of n particles.
 real(dp) function hoop_timestep(geometry, ndim, eta, n, x, v, h) result(dt)
  integer, intent(in) :: geometry, ndim, n
  real(dp), intent(in) :: eta, x(3,n), v(3,n), h(n)
  real(dp) :: rate
  integer :: i, nu
  nu = merge(2, 1, geometry == geometry_spherical)
  dt = huge(1.0_dp)
  !$omp parallel do default(none) schedule(static) reduction(min:dt) if(n >= min_parallel) &
  !$omp private(rate) shared(geometry, ndim, eta, nu, n, x, v, h)
  do i = 1, n
   rate = abs(nu*hoop_rate(geometry, ndim, eta, x(:,i), v(:,i), h(i)))
   if (rate > 0.0_dp) dt = min(dt, 1.0_dp/rate)
  enddo
  !$omp end parallel do
 end function hoop_timestep

end module geom_hoop
