!> Kick-drift-kick leapfrog (second order, one force evaluation per step):
!!   v^{n+1/2} = v^n + dt/2 a^n,  x^{n+1} = x^n + dt v^{n+1/2},
!!   derivatives at x^{n+1} with the predicted v* = v^{n+1/2} + dt/2 a^n,
!!   v^{n+1} = v^{n+1/2} + dt/2 a^{n+1},
!! and the same half kicks for every (value, rate) pair the packages declare (e, and rho
!! with the continuity equation, h with dh/dt = (h/d) div v, ...; sph_state's kick list).
!! With h from the density, h = eta (c m'/rho)^(1/d) is set after the second kick (m' = m, or
!! m / w(r) in a curvilinear geometry: the mass in the plane of the coordinates; c = 1 + eps,
!! the control h_volume, undoes the masses' lattice correction of summation density, so that
!! c m'/rho is the particle's volume and a lattice at rest keeps h = eta dx).
!! Non-linear updates are the packages' own half kicks, called before the generic ones so
!! that they see the state the kick starts from: with strength, S gets the half kicks with
!! dS/dt of eq. 12 (the forces see the predicted S), each followed by the von Mises
!! radial return (eqs. 15-17) or the Bodner-Partom relaxation; the equivalent plastic
!! strain eps_p grows by the returns of the two real half kicks (the return of the
!! predicted S does not count) and its rate over the step, used by the rate-dependent
!! yield of the next step, is (eps_p^{n+1} - eps_p^n)/dt; the plastic work per unit
!! volume W_p grows by the same corrections.  The yield and shear modulus of the first half
!! kick are those of the state at t^n, of the second half kick those of the predicted state.
module step_leapfrog
 use sph_kinds, only: dp, min_parallel
 use sph_codes, only: h_mode_density
 use sph_state, only: particle_state, run_controls, material_table, kick_pair, n_kicks, &
                      kick_v, bind_kicks
 use strength, only: plastic_update
 use damage_step, only: damage_predict, damage_correct
 use geom_hoop, only: areal_mass
 implicit none
 private
 public :: kick_drift, kick, half_step

 !> Values at the half step, kept between the two kicks of a step.
 type, public :: half_step
  type(kick_pair) :: kicks(n_kicks)
  real(dp), allocatable :: value(:,:,:)          !< (width, n, pair): v^{n+1/2}, e^{n+1/2}, ...
  real(dp), allocatable :: s(:,:), eps_p(:), w_p(:)   !< strength: S, eps_p, W_p at n+1/2
  real(dp), allocatable :: dcbrt(:)              !< damage: D^(1/3) at n+1/2
 end type half_step

contains

 !> The kick list of the state and room for the half-step values.
 subroutine half_step_init(ps, ctl, hs)
  type(particle_state), intent(in) :: ps
  type(run_controls), intent(in) :: ctl
  type(half_step), intent(inout) :: hs
  integer :: ns
  if (allocated(hs%value)) return
  call bind_kicks(ps, ctl, hs%kicks)
  allocate(hs%value(3, ps%n, n_kicks))
  ns = size(ps%s, 2)
  allocate(hs%s(6,ns), hs%eps_p(ns), hs%w_p(ns), hs%dcbrt(size(ps%dcbrt)))
 end subroutine half_step_init

 !> First half kick, drift of x, and the predicted state at the end of the step (one
 !! parallel region: every update is per particle).
 subroutine kick_drift(ps, ctl, mt, dt, hs)
  type(particle_state), intent(inout) :: ps
  type(run_controls), intent(in) :: ctl
  type(material_table), intent(in) :: mt
  real(dp), intent(in) :: dt
  type(half_step), intent(inout) :: hs
  logical :: separate
  integer :: i, k, w

  call half_step_init(ps, ctl, hs)
  ! damage caps S^{n+1/2} between strength's half kick and the generic ones: then the
  ! strength half kicks come first, in a region of their own
  separate = ctl%has_damage
  if (separate) then
   if (ctl%has_strength) call strength_kicks(ps, mt, dt, hs, .true.)
   call damage_predict(ps, ctl, mt, dt, hs%dcbrt, hs%s)
  endif
  !$omp parallel do default(none) schedule(static) private(k, w) if(ps%n >= min_parallel) &
  !$omp shared(ctl, dt, hs, mt, ps, separate)
  do i = 1, ps%n
   if (ctl%has_strength .and. .not. separate) call strength_predict(ps, mt, dt, hs, i)
   do k = 1, n_kicks
    w = size(hs%kicks(k)%value, 1)
    hs%value(1:w,i,k) = hs%kicks(k)%value(:,i) + 0.5_dp*dt*hs%kicks(k)%rate(:,i)
   enddo
   ps%x(:,i) = ps%x(:,i) + dt*hs%value(:,i,kick_v)
   call complete_kicks(dt, hs, i)
  enddo
  !$omp end parallel do
 end subroutine kick_drift

 !> Second half kick with the new derivatives; h from the density when asked (one
 !! parallel region).
 subroutine kick(ps, ctl, mt, dt, hs)
  type(particle_state), intent(inout) :: ps
  type(run_controls), intent(in) :: ctl
  type(material_table), intent(in) :: mt
  real(dp), intent(in) :: dt
  type(half_step), intent(inout) :: hs
  real(dp) :: dinv
  logical :: h_density, separate
  integer :: i

  separate = ctl%has_damage
  if (separate) then
   if (ctl%has_strength) call strength_kicks(ps, mt, dt, hs, .false.)
   call damage_correct(ps, ctl, mt, dt, hs%dcbrt)
  endif
  dinv = 1.0_dp/ctl%ndim
  h_density = ctl%h_mode == h_mode_density
  ! Scalar pow: glibc's vector pow (which gfortran may call in a vectorised loop) can
  ! differ from the scalar one in the last bit, and results must not depend on that.
  !$omp parallel do default(none) schedule(static) if(ps%n >= min_parallel) &
  !$omp shared(ctl, dinv, dt, h_density, hs, mt, ps, separate)
  !GCC$ novector
  do i = 1, ps%n
   if (ctl%has_strength .and. .not. separate) call strength_correct(ps, mt, dt, hs, i)
   call complete_kicks(dt, hs, i)
   if (h_density) ps%h(i) = ctl%h_factor*(ctl%h_volume*areal_mass(ctl%geometry, ctl%ndim, &
                              ctl%h_factor, ps%m(i), ps%x(:,i), ps%h(i))/ps%rho(i))**dinv
  enddo
  !$omp end parallel do
 end subroutine kick

 !> value = value^{n+1/2} + dt/2 rate of particle i for every integrated pair.
 subroutine complete_kicks(dt, hs, i)
  real(dp), intent(in) :: dt
  type(half_step), intent(inout) :: hs
  integer, intent(in) :: i
  integer :: k, w
  do k = 1, n_kicks
   if (.not. hs%kicks(k)%integrated) cycle
   w = size(hs%kicks(k)%value, 1)
   hs%kicks(k)%value(:,i) = hs%value(1:w,i,k) + 0.5_dp*dt*hs%kicks(k)%rate(:,i)
  enddo
 end subroutine complete_kicks

 !> Strength's half kicks of every particle (first: predict, else correct), in one region.
 subroutine strength_kicks(ps, mt, dt, hs, first)
  type(particle_state), intent(inout) :: ps
  type(material_table), intent(in) :: mt
  real(dp), intent(in) :: dt
  type(half_step), intent(inout) :: hs
  logical, intent(in) :: first
  integer :: i
  !$omp parallel do default(none) schedule(static) if(ps%n >= min_parallel) &
  !$omp shared(dt, first, hs, mt, ps)
  do i = 1, ps%n
   if (first) then
    call strength_predict(ps, mt, dt, hs, i)
   else
    call strength_correct(ps, mt, dt, hs, i)
   endif
  enddo
  !$omp end parallel do
 end subroutine strength_kicks

 !> Strength, first half kick of particle i: S^{n+1/2} with the yield of t^n, and the
 !! predicted S.
 subroutine strength_predict(ps, mt, dt, hs, i)
  type(particle_state), intent(inout) :: ps
  type(material_table), intent(in) :: mt
  real(dp), intent(in) :: dt
  type(half_step), intent(inout) :: hs
  integer, intent(in) :: i
  real(dp) :: deps, dwp, s(6)
  call strength_half_kick(ps, mt, dt, i, ps%s(:,i), ps%eps_p(i), ps%w_p(i), hs%s(:,i), &
                          deps, dwp)
  hs%eps_p(i) = ps%eps_p(i) + deps
  hs%w_p(i) = ps%w_p(i) + dwp
  ! the predicted S, with the yield of t^n (eps_p^n) and the hardness of W_p^{n+1/2}
  call strength_half_kick(ps, mt, dt, i, hs%s(:,i), ps%eps_p(i), hs%w_p(i), s, deps, dwp)
  ps%s(:,i) = s
 end subroutine strength_predict

 !> Strength, second half kick of particle i: S^{n+1}, eps_p^{n+1}, its rate over the step,
 !! W_p^{n+1}.
 subroutine strength_correct(ps, mt, dt, hs, i)
  type(particle_state), intent(inout) :: ps
  type(material_table), intent(in) :: mt
  real(dp), intent(in) :: dt
  type(half_step), intent(in) :: hs
  integer, intent(in) :: i
  real(dp) :: deps, dwp, s(6)
  call strength_half_kick(ps, mt, dt, i, hs%s(:,i), hs%eps_p(i), hs%w_p(i), s, deps, dwp)
  ps%s(:,i) = s
  ps%epsdot_p(i) = (hs%eps_p(i) + deps - ps%eps_p(i))/dt
  ps%eps_p(i) = hs%eps_p(i) + deps
  ps%w_p(i) = hs%w_p(i) + dwp
 end subroutine strength_correct

 !> One strength half kick of particle i (eq. 12, then the return of eqs. 15-17 or the
 !! Bodner-Partom relaxation): S = the corrected s0 + dt/2 dS/dt [Mbar], with the yield of
 !! the plastic strain eps_p and the hardness of the plastic work w_p [Mbar]; deps and
 !! dwp [Mbar] are what the correction adds to them.
 pure subroutine strength_half_kick(ps, mt, dt, i, s0, eps_p, w_p, s, deps, dwp)
  type(particle_state), intent(in) :: ps
  type(material_table), intent(in) :: mt
  real(dp), intent(in) :: dt                 !< the step [us]
  integer, intent(in) :: i
  real(dp), intent(in) :: s0(6), eps_p, w_p
  real(dp), intent(out) :: s(6), deps, dwp
  integer :: k
  k = ps%mat(i) + 1
  call plastic_update(mt%strength_id(k), mt%strength_par(:,k), ps%rho(i), ps%p(i), ps%e(i), &
                      eps_p, ps%epsdot_p(i), w_p, s0 + 0.5_dp*dt*ps%dsdt(:,i), 0.5_dp*dt, s, &
                      deps, dwp)
 end subroutine strength_half_kick

end module step_leapfrog
