!> One derivative evaluation: every time rate of the state, as a script of phases in which
!! each package adds its line (paper eqs. 1-17 and 24-32).
!!
!!   1 neighbours       the list, reused while every particle stays inside its skin
!!   2 pass 1           density (eq. 7; number density across materials) or its rate (eq. 1),
!!                      velocity gradient, div v, curl v
!!                      (sph_kinematics; mls_kinematics for MLS; renormalised for the
!!                      stress-difference method); skipped when pass 2 can form them itself
!!   3 per particle     EOS (pressure, sound speed; longitudinal with strength), damage (the
!!                      load, eq. 21's rate, tension and deviator as the coupling lets them
!!                      act), then the artificial stress R_i
!!   4 pass 2           bonds that break; accelerations and heating (eqs. 8, 10; 32; 31; SPH in
!!                      the pair-volume form with continuity density or more than one material),
!!                      viscosity; pairs cut by damage or broken bonds leave every pair pass
!!   5 after the pairs  dh/dt; the hoop terms of a curvilinear geometry; dS/dt (eq. 12;
!!                      damaged shear modulus); penalty contact forces; external gravity
!! In a curvilinear geometry the pair passes see the weighted masses m / w(r) (geom_hoop).
!! Optional packages are called only when active (ctl%has_<package> or their control), so a
!! deck that does not ask for them pays nothing.  The state is owned by the caller.
module step_derivs
 use sph_kinds, only: dp, i8
 use sph_codes, only: method_sph, method_stress_difference, method_mls, code_method_mls, &
                      h_mode_rate, geometry_cartesian
 use sph_state, only: particle_state, run_controls, material_table
 use neigh_cells, only: neighbour_list, update_neighbours
 use bnd_ghosts, only: ghost_list, ghost_int_columns
 use sph_kinematics, only: kinematics
 use sph_mls, only: basis_size, mls_ghost_coefficients, stiffness_max
 use sph_mls_kinematics, only: mls_kinematics
 use viscosity, only: viscosity_params
 use pair_cache, only: force_cache, build_force_cache
 use pair_kernel, only: pair_kernel_t, kernel_choice
 use pass2_sph, only: forces_sph
 use pass2_stress_difference, only: forces_stress_difference
 use pass2_mls, only: forces_mls
 use sph_artificial_stress, only: artificial_stress
 use eos, only: eos_update
 use strength, only: stress_rates, longitudinal_speed
 use ext_gravity, only: add_gravity
 use contact, only: contact_forces
 use geom_hoop, only: weighted_masses, hoop_terms, hoop_divergence
 use damage_pairs, only: pair_rule, pair_rule_setup
 use damage_step, only: damage_state, damage_shear
 use damage_bonds, only: break_bonds
 use sph_codes, only: damage_coupling_yield_shear
 implicit none
 private
 public :: derivatives, pressure_and_speed

contains

 !> All time derivatives of the state at time t [us]: neighbours, eq. 7 or 1, EOS, eqs. 8 and 10
 !! or 32 (and 12).
 subroutine derivatives(ps, ctl, mt, nl, gl, t)
  type(particle_state), intent(inout) :: ps
  type(run_controls), intent(in) :: ctl
  type(material_table), intent(in) :: mt
  type(neighbour_list), intent(inout) :: nl
  type(ghost_list), intent(inout) :: gl      !< ghost particles of the boundary planes
  real(dp), intent(in) :: t
  real(dp), allocatable :: gradv(:,:,:), bmat(:,:,:), rart(:,:), coef(:,:,:), mw(:), wt(:)
  integer, allocatable :: order_used(:), mls_flag(:), flage(:), stiff(:), todo(:)
  type(force_cache) :: cache
  type(viscosity_params) :: visc
  type(pair_kernel_t) :: kc
  type(pair_rule) :: rule
  real(dp), allocatable, target :: seff(:,:), heff(:)
  real(dp), pointer, contiguous :: sforce(:,:), hpair(:)
  logical :: fused, any_mls, all_mls, summation, art, guard_late
  real(dp), allocatable :: rowsum(:), divb(:)
  integer :: ns, nb, nr, nm, mb

  ns = size(ps%s, 2)
  kc = kernel_choice(ctl%kernel, ctl%ndim)
  summation = .not. ctl%continuity
  allocate(gradv(3,3,ns))
  ! Correction matrices only for the stress-difference method; MLS coefficients only when
  ! some particle's stress acts through MLS (method mls, or a material's method = mls).
  nb = merge(ps%n, 1, ctl%method == method_stress_difference)
  allocate(bmat(3,3,nb))
  any_mls = ctl%method == method_mls .or. &
            (ctl%method == method_sph .and. any(mt%method_id == code_method_mls))
  nm = merge(ps%n, 1, any_mls)
  mb = basis_size(ctl%ndim, ctl%mls_order)
  allocate(order_used(nm), mls_flag(nm))
  if (ctl%method == method_mls) then
   mls_flag = 1
  elseif (any_mls) then
   mls_flag = merge(1, 0, mt%method_id(ps%mat + 1) == code_method_mls)
  endif
  all_mls = any_mls .and. all(mls_flag == 1)
  ! 1 neighbours, and the masses of the pair sums
  allocate(mw(ps%n), wt(ps%n))
  call weighted_masses(ctl%geometry, ctl%ndim, ctl%h_factor, ps%n, ps%x, ps%h, ps%m, mw, wt)
  call update_neighbours(nl, ps%n, ctl%ndim, ps%x, ps%h, ps%x0, ps%h0, ctl%planes, t, gl)
  allocate(coef(0:3,mb,merge(ps%n + gl%n, 1, any_mls)))   ! ghosts' columns after n
  ! pairs cut by damage or broken bonds; h of the pair sums (Randles' reduction)
  call pair_rule_setup(ps, ctl, mt, gl, rule, heff)
  hpair => ps%h
  if (size(heff) == ps%n) hpair => heff
  ! 2 pass 1: the velocity gradient moves into the force pass when no switch or correction
  ! needs it first: for SPH that is one pair pass when the densities are evolved, for MLS
  ! two (A_i, then the forces).
  fused = .not. ctl%balsara .and. ctl%method /= method_stress_difference .and. &
          (.not. summation .or. all_mls)
  if (.not. (fused .or. all_mls)) &
   call kinematics(kc, ps%n, ctl%ndim, ns, nb, ps%x, ps%v, hpair, mw, nl%start, nl%list, gl, &
                   summation, ps%rho, ps%drhodt, ps%divv, ps%curlv, ps%nneigh, gradv, bmat, rule, &
                   ps%mat)
  order_used = -1
  ! MLS's stiffness guard: checked in pass 2 (which forms the same row sums) when no pair rule,
  ! ghost or pass-1 velocity gradient makes pass 2's sums differ from pass 1's
  guard_late = fused .and. .not. rule%active .and. gl%n == 0
  if (any_mls) call mls_kinematics(kc, ps%n, ctl%ndim, ctl%mls_order, mb, ns, ps%x, ps%v, hpair, &
                                   mw, nl%start, nl%list, gl, mls_flag, summation .and. all_mls, &
                                   .not. fused, ps%rho, ps%drhodt, ps%divv, ps%curlv, ps%nneigh, &
                                   gradv, coef, order_used, rule, .not. guard_late)
  ! 3 per particle: EOS, damage, then the artificial stress R_i (epsilon > 0 only)
  call pressure_and_speed(ps, ctl, mt)
  sforce => ps%s
  if (ctl%has_damage) call damage_state(ps, ctl, mt, seff)
  if (allocated(seff)) then
   if (size(seff, 2) == ns .and. ns == ps%n) sforce => seff
  endif
  nr = merge(ps%n, 1, ctl%art_epsilon > 0.0_dp)
  allocate(rart(6,nr))
  if (nr == ps%n) call artificial_stress(ps%n, ctl%ndim, ns, ps%rho, ps%p, sforce, &
                                         ctl%art_epsilon, rart)
  ! 4 pass 2, by method
  art = nr == ps%n
  visc = viscosity_params(ctl%alpha, ctl%beta, ctl%eta2, ctl%balsara)
  divb = ps%divv                ! Balsara's switch sees the divergence of the flow (geom_hoop)
  if (ctl%balsara .and. ctl%geometry /= geometry_cartesian) &
   call hoop_divergence(ctl%geometry, ctl%ndim, ctl%h_factor, ps%n, ps%x, ps%v, ps%h, divb)
  call build_force_cache(kc, ps%n, ctl%ndim, ns, nr, &
                         merge(ps%n, 0, ctl%geometry /= geometry_cartesian), ctl%balsara, &
                         any_mls .or. ctl%method == method_stress_difference .or. ctl%has_damage &
                         .or. ctl%has_contact, &
                         ps%x, ps%v, hpair, mw, wt, ps%rho, ps%p, ps%cs, divb, ps%curlv, &
                         sforce, rart, gl, cache)
  if (rule%bonds) call break_bonds(ps%n, ctl%bond_criterion, ctl%has_strength, cache, nl%start, &
                                   nl%list, rule)
  if (any_mls) then
   ! the ghosts' coefficients and methods are their sources', seen through the boundary
   allocate(flage(ps%n+gl%n))
   call mls_ghost_coefficients(ctl%ndim, mb, ps%n, gl, coef)
   flage(1:ps%n) = mls_flag
   call ghost_int_columns(gl, ps%n, flage)
   allocate(rowsum(merge(ps%n, 0, guard_late)), todo(0))
   call forces_mls(ps%n, ctl%ndim, ctl%has_strength, art, ctl%art_n, visc, cache, nl%start, &
                   nl%list, mb, coef, flage, fused, ctl%continuity, ps%a, ps%dedt, ps%vsig, &
                   ps%drhodt, ps%divv, ps%curlv, ps%nneigh, gradv, rule, todo, rowsum)
   if (guard_late) then
    ! the particles whose basis is too stiff get pass 1 with the guard, then they and their
    ! neighbours pass 2 again: the result is that of the guard in pass 1
    stiff = merge(1, 0, mls_flag == 1 .and. order_used >= 1)
    where (stiff == 1) stiff = merge(1, 0, .not. (rowsum <= &
           stiffness_max(max(order_used, 1))*kc%grad_norm))
    if (any(stiff == 1)) then
     call mls_kinematics(kc, ps%n, ctl%ndim, ctl%mls_order, mb, ns, ps%x, ps%v, hpair, mw, &
                         nl%start, nl%list, gl, stiff, summation .and. all_mls, .false., ps%rho, &
                         ps%drhodt, ps%divv, ps%curlv, ps%nneigh, gradv, coef, order_used, rule, &
                         .true.)
     todo = neighbours_of(ps%n, nl%start, nl%list, stiff)
     call forces_mls(ps%n, ctl%ndim, ctl%has_strength, art, ctl%art_n, visc, cache, nl%start, &
                     nl%list, mb, coef, flage, fused, ctl%continuity, ps%a, ps%dedt, ps%vsig, &
                     ps%drhodt, ps%divv, ps%curlv, ps%nneigh, gradv, rule, todo, rowsum)
    endif
   endif
  elseif (ctl%method == method_stress_difference) then
   call forces_stress_difference(ps%n, ctl%ndim, ctl%has_strength, art, ctl%art_n, visc, cache, &
                                 nl%start, nl%list, bmat, ps%divv, gradv, ps%a, ps%dedt, ps%vsig, &
                                 rule)
  else
   call forces_sph(ps%n, ctl%ndim, ctl%has_strength, art, ctl%art_n, visc, cache, nl%start, &
                   nl%list, fused, ctl%continuity .or. mt%nmat > 1, ps%a, ps%dedt, ps%vsig, &
                   ps%drhodt, ps%divv, ps%curlv, ps%nneigh, gradv, rule)
  endif
  if (any_mls .and. ctl%has_mls) ps%mls_order = order_used
  ! 5 after the pair pass (h follows the divergence of the flow: geom_hoop)
  if (ctl%geometry /= geometry_cartesian) &
   call hoop_terms(ctl%geometry, ctl%ndim, ctl%h_factor, ps%n, ns, &
                   .not. (any_mls .or. ctl%method == method_stress_difference), ps%x, ps%v, &
                   ps%h, ps%rho, sforce, ps%divv, ps%drhodt, ps%a, ps%dedt, gradv)
  if (ctl%h_mode == h_mode_rate) then
   ps%dhdt = (ps%h/ctl%ndim)*ps%divv
  else
   ps%dhdt = 0.0_dp
  endif
  if (ctl%has_strength) call stress_rates(ps%n, mt%nmat, size(mt%strength_par, 1), ps%mat, &
                                          mt%strength_id, mt%strength_par, ps%rho, ps%p, &
                                          ps%e, ps%s, gradv, ps%dsdt)
  if (ctl%has_damage .and. ctl%has_strength .and. &
      ctl%damage_coupling == damage_coupling_yield_shear) call damage_shear(ps, mt, gradv)
  if (ctl%has_contact) call contact_forces(ps%n, ctl%ndim, rule%contact, cache%hot, nl%start, &
                                          nl%list, ps%a, ps%dedt, ps%contact_energy, &
                                          ps%contact_rate)
  if (any(ctl%gravity /= 0.0_dp)) call add_gravity(ps%n, ctl%gravity, ps%a)
 end subroutine derivatives

 !> 1 for the particles with mark = 1 and for those with such a particle in their list, else 0.
 function neighbours_of(n, nstart, nlist, mark) result(near)
  integer, intent(in) :: n
  integer(i8), intent(in) :: nstart(n+1)
  integer, intent(in) :: nlist(*), mark(n)
  integer :: near(n)
  integer :: i
  !$omp parallel do default(none) schedule(static) shared(n, nstart, nlist, mark, near)
  do i = 1, n
   near(i) = mark(i)
   if (near(i) == 0 .and. nstart(i+1) > nstart(i)) &
    near(i) = maxval(mark(nlist(nstart(i):nstart(i+1)-1)))
  enddo
  !$omp end parallel do
 end function neighbours_of

 !> Pressure from the EOS and the signal speed: bulk, or longitudinal with strength.
 subroutine pressure_and_speed(ps, ctl, mt)
  type(particle_state), intent(inout) :: ps
  type(run_controls), intent(in) :: ctl
  type(material_table), intent(in) :: mt
  call eos_update(ps%n, mt%nmat, size(mt%eos_par, 1), ps%mat, mt%eos_id, mt%eos_par, ps%rho, &
                  ps%e, ps%p, ps%cs)
  if (ctl%has_strength) call longitudinal_speed(ps%n, mt%nmat, size(mt%strength_par, 1), &
                                                ps%mat, mt%strength_id, mt%strength_par, &
                                                ps%rho, ps%p, ps%e, ps%cs)
 end subroutine pressure_and_speed

end module step_derivs
