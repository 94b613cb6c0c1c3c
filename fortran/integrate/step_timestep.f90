!> The next time step and the state check after every step.
!!
!! Every package votes on the step with a named reason (sph_codes' vote_* codes; the caller
!! reports which one limited it): hydrodynamics with the Courant limit h_i / vsig_i and the
!! acceleration limit sqrt(h_i / |a_i|), a curvilinear geometry with the hoop limit (the weight
!! of no ring or shell changes by more than cfl of itself, geom_hoop); dt = cfl min over votes
!! and particles.  Damage limits
!! the change of D^(1/3) in one step to damage_max_change: dt <= max_change / d(D^(1/3))/dt
!! of the particles below their cap (not scaled by cfl; miluphcuda's limiter).  The check
!! is the generated one of the declared fields (finite, positive) and the domain box.
module step_timestep
 use sph_kinds, only: dp, min_parallel
 use sph_codes, only: vote_courant, vote_acceleration, vote_damage, vote_hoop, check_domain, &
                      geometry_cartesian
 use geom_hoop, only: hoop_timestep
 use sph_state, only: particle_state, run_controls, state_check
 use damage_point, only: damage_top
 implicit none
 private
 public :: timestep, first_bad

contains

 !> Next dt [us] = cfl min of the votes, what limits it, and the first bad particle of the
 !! state (as first_bad), in one pass over the particles.
 subroutine timestep(ps, ctl, dt, limiter, bad, check)
  type(particle_state), intent(in) :: ps
  type(run_controls), intent(in) :: ctl
  real(dp), intent(out) :: dt
  integer, intent(out) :: limiter, bad, check
  real(dp) :: dtc, dta, dtd, dth, amag
  integer :: i

  dtc = huge(1.0_dp)
  dta = huge(1.0_dp)
  bad = huge(1)
  !$omp parallel do default(none) schedule(static) private(amag) reduction(min:dtc,dta,bad) &
  !$omp if(ps%n >= min_parallel) shared(ctl, ps)
  do i = 1, ps%n
   dtc = min(dtc, ps%h(i)/ps%vsig(i))
   amag = sqrt(ps%a(1,i)**2 + ps%a(2,i)**2 + ps%a(3,i)**2)
   if (amag > 0.0_dp) dta = min(dta, sqrt(ps%h(i)/amag))
   if (particle_check(ps, ctl, i) /= 0) bad = min(bad, i)
  enddo
  !$omp end parallel do
  limiter = vote_courant
  if (dta < dtc) limiter = vote_acceleration
  dt = ctl%cfl*min(dtc, dta)
  if (ctl%geometry /= geometry_cartesian) then
   dth = ctl%cfl*hoop_timestep(ctl%geometry, ctl%ndim, ctl%h_factor, ps%n, ps%x, ps%v, ps%h)
   if (dth < dt) then
    dt = dth
    limiter = vote_hoop
   endif
  endif
  call bad_and_check(ps, ctl, bad, check)
  if (.not. ctl%has_damage) return
  dtd = huge(1.0_dp)
  !$omp parallel do default(none) schedule(static) reduction(min:dtd) if(ps%n >= min_parallel) &
  !$omp shared(ctl, ps)
  do i = 1, ps%n
   if (ps%dcbrtdt(i) <= 0.0_dp) cycle
   if (ps%dcbrt(i) >= damage_top(max(ps%n_active(i), ps%n_load(i)), &
                                 int(ps%flaws_start(i+1) - ps%flaws_start(i)))) cycle
   dtd = min(dtd, ctl%damage_max_change/ps%dcbrtdt(i))
  enddo
  !$omp end parallel do
  if (dtd < dt) then
   dt = dtd
   limiter = vote_damage
  endif
 end subroutine timestep

 !> The first particle whose state fails a check (0: none), and which check it failed.
 subroutine first_bad(ps, ctl, bad, check)
  type(particle_state), intent(in) :: ps
  type(run_controls), intent(in) :: ctl
  integer, intent(out) :: bad, check
  integer :: i
  bad = huge(1)
  !$omp parallel do default(none) schedule(static) reduction(min:bad) if(ps%n >= min_parallel) &
  !$omp shared(ctl, ps)
  do i = 1, ps%n
   if (particle_check(ps, ctl, i) /= 0) bad = min(bad, i)
  enddo
  !$omp end parallel do
  call bad_and_check(ps, ctl, bad, check)
 end subroutine first_bad

 !> bad = 0 and check = 0 when no particle failed (bad = huge), else the check bad failed.
 subroutine bad_and_check(ps, ctl, bad, check)
  type(particle_state), intent(in) :: ps
  type(run_controls), intent(in) :: ctl
  integer, intent(inout) :: bad
  integer, intent(out) :: check
  if (bad == huge(1)) then
   bad = 0
   check = 0
  else
   check = particle_check(ps, ctl, bad)
  endif
 end subroutine bad_and_check

 !> The declared field checks of particle i, then the domain box (0: fine).
 integer function particle_check(ps, ctl, i)
  type(particle_state), intent(in) :: ps
  type(run_controls), intent(in) :: ctl
  integer, intent(in) :: i
  particle_check = state_check(ps, ctl, i)
  if (particle_check == 0 .and. .not. all(ps%x(:,i) >= ctl%domain(1:3) .and. &
                                          ps%x(:,i) <= ctl%domain(4:6))) &
   particle_check = check_domain
 end function particle_check

end module step_timestep
