!> The stepping calls of the API: leapfrog steps to a target time, and one derivative
!! evaluation with its time step.  The state arrays are owned by the caller; this module
!! keeps only scratch (the neighbour list and the half-step values live for one call).
module step_driver
 use sph_kinds, only: dp
 use sph_codes, only: status_done, status_step_budget, status_bad_state, &
                      status_time_step_collapse, vote_courant
 use sph_state, only: particle_state, run_controls, material_table
 use neigh_cells, only: neighbour_list
 use bnd_ghosts, only: ghost_list
 use step_derivs, only: derivatives, pressure_and_speed
 use step_leapfrog, only: kick_drift, kick, half_step
 use step_timestep, only: timestep, first_bad
 use sph_smoothing, only: conservative_smoothing
 use pair_kernel, only: kernel_choice
 use kernels, only: kernel_support
 implicit none
 private
 public :: advance, step_derivatives_and_dt

contains

 !> Derivatives of the state, the next dt, what limits it, and the first bad particle
 !! (bad = its 1-based index times 1000 plus the failed check code; 0: none).
 subroutine step_derivatives_and_dt(ps, ctl, mt, dt, limiter, bad, check)
  type(particle_state), intent(inout) :: ps
  type(run_controls), intent(in) :: ctl
  type(material_table), intent(in) :: mt
  real(dp), intent(out) :: dt
  integer, intent(out) :: limiter, bad, check
  type(neighbour_list) :: nl
  type(ghost_list) :: gl
  nl%skin = ctl%skin
  nl%reach = 0.5_dp*kernel_support(ctl%kernel)
  call derivatives(ps, ctl, mt, nl, gl)
  call timestep(ps, ctl, dt, limiter)
  call first_bad(ps, ctl, bad, check)
 end subroutine step_derivatives_and_dt

 !> Leapfrog steps from t towards t_end (at most max_steps), stopping on a bad state.
 subroutine advance(ps, ctl, mt, t, t_end, dt, max_steps, nsteps, status, bad, check, &
                    limiter, builds)
  type(particle_state), intent(inout) :: ps
  type(run_controls), intent(in) :: ctl
  type(material_table), intent(in) :: mt
  real(dp), intent(inout) :: t, dt          !< time and proposed next step [us]
  real(dp), intent(in) :: t_end
  integer, intent(in) :: max_steps
  integer, intent(out) :: nsteps, status, bad, check, limiter, builds
  type(neighbour_list) :: nl
  type(ghost_list) :: gl
  type(half_step) :: hs
  real(dp) :: dtu
  logical :: last

  nl%skin = ctl%skin
  nl%reach = 0.5_dp*kernel_support(ctl%kernel)
  builds = 0
  nsteps = 0
  status = status_done
  limiter = vote_courant
  call first_bad(ps, ctl, bad, check)   ! a state that is bad on entry is not stepped
  if (bad > 0) then
   status = status_bad_state
   return
  endif
  do while (t < t_end)
   if (nsteps >= max_steps) then
    status = status_step_budget
    exit
   endif
   last = t + dt >= t_end
   dtu = merge(t_end - t, dt, last)
   call kick_drift(ps, ctl, mt, dtu, hs)
   call derivatives(ps, ctl, mt, nl, gl)
   call kick(ps, ctl, mt, dtu, hs)
   if (ctl%smoothing_alpha > 0.0_dp) &
    call conservative_smoothing(kernel_choice(ctl%kernel, ctl%ndim), ps%n, size(ps%s, 2), &
                                ctl%smoothing_alpha, ps%x, ps%m, ps%rho, ps%h, ps%mat, &
                                nl%start, nl%list, gl, ps%v, ps%e, ps%s)
   t = merge(t_end, t + dtu, last)
   nsteps = nsteps + 1
   call timestep(ps, ctl, dt, limiter)
   call first_bad(ps, ctl, bad, check)
   if (bad > 0) then
    status = status_bad_state
    exit
   endif
   if (dt < ctl%dt_min) then
    status = status_time_step_collapse
    exit
   endif
  enddo
  call pressure_and_speed(ps, ctl, mt)
  builds = nl%builds
 end subroutine advance

end module step_driver
