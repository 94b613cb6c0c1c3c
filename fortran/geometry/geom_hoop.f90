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
!! (the pressure has no hoop force: sigma_rr - sigma_hh = S_rr - S_hh; a_z's term is in the
!! weighed pair terms of SPH, below).
!! The pair terms of pass 2 are weighed so that they conserve the true axial momentum and the
!! total energy sum_i m_i (e_i + v_i^2/2) exactly in the semi-discrete equations, with heat
!! that depends on velocity differences only along the axis (weigh_pair): every term of pair
!! (i, j) at particle i is multiplied by s_ij / w_i, with the symmetric pair weight
!! s_ij = (w_i + w_j) / 2, and s_ij = 0 across the axis (j a ghost of the axis plane: the far
!! side of ring j, whose radial force alone is kept, below).  On the lattice (cubic kernel,
!! h = 1.5 dx) the weighed sums are the plane ones from the third row on; the first row's axial
!! gradient is 3% high and its compression heating 5% (the second row's 2%).  The weight pulls
!! the radial pressure and stress forces towards the axis by sigma_rr / (rho r) (the
!! conservative form, (1/w) div (w sigma)); the difference from the unweighted radial force is
!! given back as a hoop force, so that the radial pressure force is the plane one (Spheral's),
!! and the work of that hoop force is heat: the part of i's stress on i is i's heat; that of
!! j's stress on i is i's heat when it heats i (i is slowed), j's when it would cool i (j's
!! pressure pushes i away: the energy is j's), so that gas pushed by a hot neighbour is not
!! cooled (a Sedov blast in RZ).  To leading order the heat is sum_h (S_hh - P) v_r / (rho r),
!! the hoop heating above.  The artificial viscosity keeps its weight: its pair stress acts
!! along the pair, so that it has no hoop component, and its conservative form pulls towards
!! the axis by its radial component over rho r (what 1D spherical Noh needs: its plateau is 13%
!! low with the viscosity's radial force unweighted); a transverse viscous stress
!! Q_hh = lambda Q_rr gives back the part lambda of that pull (pair_hoop_force), lambda the
!! transverse eigenvalue of the viscous plane tensor sum_j m'_j Pi_ij dx (x) grad W over its
!! radial component (1/4 in 1D, between the 1/3 and 1/5 of the linear and quadratic terms of
!! an isotropic neighbourhood), which makes a planar shock along the axis of RZ feel no hoop
!! force, and its work is heat.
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
!! Balsara's switch and the rate of h (smoothing = rate) take the divergence of the flow, the
!! plane one plus nu v_r / r (hoop_divergence): next to the axis a mushrooming solid stretches
!! radially at a nearly constant density, where the plane divergence is -nu v_r / r; on it h
!! shrank with the areal density and the first rows lost their radial neighbours (the RZ
!! Taylor bar broke up at the axis), and the switch kept the viscosity on.
module geom_hoop
 use sph_kinds, only: dp, pi, min_parallel
 use sph_codes, only: geometry_cartesian, geometry_cylindrical, geometry_spherical
 implicit none
 private

 public :: weighted_masses, areal_mass, hoop_terms, hoop_timestep, weigh_pair, pair_hoop_force, &
           hoop_divergence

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

 !> Weighs one pair (i, j) of weights wi, wj at radial coordinates ri, rj [cm] (< 0: a ghost
 !! across the axis or centre) moving at radial velocities vri, vrj [cm/us] (module header):
 !! the rates ai [cm/us^2] and dei [cm^2/us^3] of particle i hold the pair's unweighted terms
 !! on top of a0, d0; they are weighed by s_ij / wi, s_ij = (wi + wj)/2, 0 across the axis.
 !! What the weight takes from the radial (coordinate rad) force of the pressure and stress
 !! terms is added to the hoop force hoop [cm/us^2]; the work of this hoop force, on i and on j,
 !! of i's own stress is i's heat (tjr [cm/us^2]: the radial force of j's stress on i).  The
 !! viscous term, mpij = m'_j Pi_ij [cm^4/us^2 in RZ], keeps its weight: qv sums its plane
 !! tensor m'_j Pi_ij dx (x) grad W [cm^2/us^2] (zz, rr, zr in RZ; the radial one in 1D) and,
 !! in qv(4), what the weight adds to its radial force [cm/us^2].
 pure subroutine weigh_pair(wi, wj, ri, rj, vri, vrj, rad, mpij, dx, gw, tjr, a0, d0, ai, dei, &
                            hoop, qv)
  real(dp), intent(in) :: wi, wj, ri, rj, vri, vrj, mpij, dx(3), gw(3), tjr, a0(3), d0
  integer, intent(in) :: rad
  real(dp), intent(inout) :: ai(3), dei, hoop, qv(4)
  real(dp) :: s, g, stress, own, pushed, pushes
  s = 0.0_dp
  if ((ri < 0.0_dp) .eqv. (rj < 0.0_dp)) s = 0.5_dp*(wi + wj)
  g = s/wi
  stress = ai(rad) - a0(rad) + mpij*gw(rad)
  own = stress - tjr
  hoop = hoop + (1.0_dp - g)*stress
  ai = a0 + g*(ai - a0)
  pushed = vri*(1.0_dp - g)*tjr          ! work on i of the hoop force of j's stress
  pushes = -vrj*(wj - s)*own/wi          ! on j of that of i's stress, per unit mass of i
  dei = d0 + g*(dei - d0) - vri*(1.0_dp - g)*own - merge(pushed, 0.0_dp, pushed <= 0.0_dp) &
        - merge(pushes, 0.0_dp, pushes > 0.0_dp)
  qv = qv + mpij*[dx(1)*gw(1), dx(rad)*gw(rad), dx(1)*gw(rad), (1.0_dp - g)*gw(rad)]
 end subroutine weigh_pair

 !> Adds to particle i's acceleration ai [cm/us^2] and heating dei [cm^2/us^3] the hoop force
 !! of its pair terms: hoop [cm/us^2], less the part of the viscous weight's radial force qv(4)
 !! that the transverse viscous stress takes back (the ratio of the transverse eigenvalue of
 !! the viscous plane tensor qv(1:3) to its radial component; 1/4 in 1D), whose work at the
 !! radial velocity vr [cm/us] is i's heat (weigh_pair booked that of hoop; module header).
 pure subroutine pair_hoop_force(ndim, vr, hoop, qv, ai, dei)
  integer, intent(in) :: ndim
  real(dp), intent(in) :: vr, hoop, qv(4)
  real(dp), intent(inout) :: ai(3), dei
  real(dp) :: mean, half, ratio
  ratio = 0.25_dp
  if (ndim == 2) then
   mean = 0.5_dp*(qv(1) + qv(2))
   half = sqrt(0.25_dp*(qv(1) - qv(2))**2 + qv(3)**2)
   ratio = 0.0_dp
   if (qv(2) < 0.0_dp) ratio = min(1.0_dp, (mean + half)/qv(2))
  endif
  ai(ndim) = ai(ndim) + hoop - ratio*qv(4)
  dei = dei + vr*ratio*qv(4)
 end subroutine pair_hoop_force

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
 !! heating is pass 2's pair work share).  When the pair pass weighed its terms (weighed:
 !! weigh_pair), its axial stress force is the conservative one and holds S_zr / (rho r) already.
 subroutine hoop_terms(geometry, ndim, eta, n, ns, weighed, x, v, h, rho, s, divv, drhodt, a, &
                       dedt, gradv)
  integer, intent(in) :: geometry, ndim, n, ns
  logical, intent(in) :: weighed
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
  !$omp shared(geometry, n, ndim, eta, nu, rad, strength, weighed, x, v, h, rho, s, divv) &
  !$omp shared(drhodt, a) &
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
   if (ndim == 2 .and. .not. weighed) force(1) = s(4,i)*rinv/rho(i)      ! S_zr, Voigt xy
   a(:,i) = a(:,i) + force
   dedt(i) = dedt(i) - (v(1,i)*force(1) + v(2,i)*force(2) + v(3,i)*force(3))
  enddo
  !$omp end parallel do
 end subroutine hoop_terms

 !> The hoop part nu v_r / r (hoop_rate) of the divergence [1/us] of n particles at x [cm]
 !! moving at v [cm/us] added to divv [1/us]: the plane divergence of the pair sums becomes the
 !! divergence of the flow, which Balsara's switch needs before the hoop terms are added.
 subroutine hoop_divergence(geometry, ndim, eta, n, x, v, h, divv)
  integer, intent(in) :: geometry, ndim, n
  real(dp), intent(in) :: eta, x(3,n), v(3,n), h(n)   !< h / dx, positions, velocities, h
  real(dp), intent(inout) :: divv(n)
  integer :: i, nu
  nu = merge(2, 1, geometry == geometry_spherical)
  !$omp parallel do default(none) schedule(static) if(n >= min_parallel) &
  !$omp shared(geometry, ndim, eta, nu, n, x, v, h, divv)
  do i = 1, n
   divv(i) = divv(i) + nu*hoop_rate(geometry, ndim, eta, x(:,i), v(:,i), h(i))
  enddo
  !$omp end parallel do
 end subroutine hoop_divergence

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
