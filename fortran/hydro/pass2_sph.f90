!> Second pair pass of standard SPH: accelerations and heating of every particle.
!!
!! Momentum (paper eq. 8) and energy (eq. 10) for the full stress tensor sigma = -P I + S
!! (eq. 3), in the pair-volume form of Ott & Schnetter (2003, "A modified SPH approach for
!! fluids with large density differences", arXiv:physics/0303112), plus the Monaghan-Gingold
!! artificial viscosity Pi_ij (viscosity.f90):
!!   dv_i/dt = sum_j m_j [ (S_i + S_j - (P_i + P_j) I)/(rho_i rho_j) - Pi_ij I ] . grad_i W_ij
!!   de_i/dt = sum_j m_j [ (P_i/(rho_i rho_j) + Pi_ij/2) v_ij . grad_i W_ij
!!                         - v_ij . (S_i/(rho_i rho_j)) . grad_i W_ij ]
!! with v_ij = v_i - v_j, when the density is evolved (continuity, `volumes`); for equal
!! densities, and with summation density (rho_i/rho_j replaced by 1), eqs. 8 and 10.  The heating is
!! (sigma_i/rho_i) : L_i with the velocity gradient L_i of the volumes m_j/rho_j (eq. 11), the
!! one that drives the continuity density (pass 1) and the deviatoric stress: so de = -P dV
!! holds particle by particle also where neighbours' densities differ (a tungsten-alumina
!! contact, a debris cloud), which eq. 10's m_j/rho_i^2 weights break by the density ratio.
!! Summation density keeps eqs. 8 and 10: there d rho_i/dt = sum_j m_j v_ij . grad_i W_ij and
!! pass 1's gradient has the weights m_j/rho_i, which eq. 10 matches.
!! Momentum and total energy stay conserved exactly in the semi-discrete equations (each
!! pair term is antisymmetric).  Without strength the S terms are not evaluated.  Each
!! particle also gets its signal speed vsig_i = c_i + 1.2 (alpha c_i + beta max_j mu_ij).
!!
!! Artificial stress (art; Monaghan 2000, Gray, Monaghan & Swift 2001): the per-particle R_i
!! of sph_artificial_stress (a stress over rho_i^2) enters like an extra stress, in the same
!! pair-volume form,
!!   dv_i/dt += sum_j m_j f_ij^n (R_i rho_i/rho_j + R_j rho_j/rho_i) . grad_i W_ij,
!!   de_i/dt -= sum_j m_j f_ij^n v_ij . R_i (rho_i/rho_j) . grad_i W_ij,
!! f_ij = W(r_ij, h_ij)/W(dx_ij, h_ij) with the mean spacing dx_ij of the pair
!! (sph_artificial_stress's pair_factor), which keeps the exact conservation.
!!
!! Curvilinear geometry (cache%w allocated: the masses of the cache are m' = m / w): each
!! pair's terms are weighed by geom_hoop's weigh_pair, which also forms the hoop force of the
!! pair terms and its heat (pair_hoop_force), so that the true axial momentum and the total
!! energy sum_i m_i (e_i + v_i^2/2) are conserved exactly (geom_hoop's header).
!!
!! Fused mode (continuity density without the Balsara switch, where nothing of this pass
!! depends on pass 1): the same loop also forms what pass 1 would, the velocity gradient with
!! the volumes m_j/rho_j of eq. 11, so div v, the density rate (eq. 1), |curl v|, the neighbour
!! counts and (strength) dv/dx, and sph_kinematics is not called: one pair pass per step.
!!
!! The loop over a particle's neighbours runs in blocks of packed pairs (pair_blocks'
!! pack_pairs: kernel gradient, v_ij, viscosity), then one loop per term over the block
!! (pressure, and only when the run has them the artificial stress, the stress and the ring
!! weights), loops without branches that the compiler vectorises, and last the sums, in list
!! order.  Every pair term is formed by the same operations as one pair at a time, and
!! the sums add them in the same order: the results are the same bits.
module pass2_sph
 use sph_kinds, only: dp, i8, min_parallel, pair_chunk
 use pair_cache, only: force_cache, c_x, c_v, c_rho, c_prho2, c_cs, c_vol
 use pair_blocks, only: pair_block, block, pack_pairs
 use viscosity, only: viscosity_params
 use sph_artificial_stress, only: art_block_terms
 use sph_kinematics, only: velocity_rates
 use damage_pairs, only: pair_rule
 use geom_hoop, only: weigh_pair, pair_hoop_force
 use utils_tensor, only: voigt_dot
 implicit none
 private
 public :: forces_sph

 !> What a particle's pair sums need of its options (forces_sph's arguments).
 type :: pass_options
  integer :: ndim = 3
  logical :: strength = .false., art = .false., fused = .false., volumes = .false., &
             curvilinear = .false.
  integer :: nexp = 4
 end type pass_options

contains

 !> a [cm/us^2], de/dt [cm^2/us^3] and signal speeds of n particles (eqs. 8, 10).
 subroutine forces_sph(n, ndim, strength, art, nexp, visc, cache, nstart, nlist, fused, &
                       volumes, a, dedt, vsig, drhodt, divv, curlv, nneigh, gradv, rule)
  integer, intent(in) :: n, ndim
  logical, intent(in) :: strength, art   !< deviatoric stress; artificial stress
  integer, intent(in) :: nexp            !< exponent n of f_ij^n
  type(viscosity_params), intent(in) :: visc
  type(force_cache), intent(in) :: cache
  integer(i8), intent(in) :: nstart(n+1)
  integer, intent(in) :: nlist(*)
  logical, intent(in) :: fused           !< also do the work of pass 1 (see above)
  logical, intent(in) :: volumes         !< pair-volume form (continuity density), else eqs. 8, 10
  real(dp), intent(out) :: a(3,n), dedt(n), vsig(n)
  real(dp), intent(inout) :: drhodt(n), divv(n), curlv(n)   !< formed when fused
  integer, intent(inout) :: nneigh(n)                        !< formed when fused
  real(dp), intent(inout) :: gradv(3,3,*)                    !< formed when fused (strength)
  type(pair_rule), intent(in) :: rule    !< pairs cut by damage or broken bonds
  type(pass_options) :: opt
  real(dp) :: gv(3,3), ai(3), dei, mumax
  integer :: i, nn

  opt = pass_options(ndim, strength, art, fused, volumes, allocated(cache%w), nexp)
  !$omp parallel do default(none) schedule(dynamic, pair_chunk) if(n >= min_parallel) &
  !$omp shared(n, opt, visc, cache, nstart, nlist, a, dedt, vsig, drhodt, divv, curlv) &
  !$omp shared(nneigh, gradv, rule) private(gv, ai, dei, mumax, nn)
  do i = 1, n
   call particle_sums(i, opt, visc, cache, nstart(i), nstart(i+1) - 1, nlist, rule, ai, dei, &
                      mumax, gv, nn)
   if (opt%fused) then
    nneigh(i) = nn
    call velocity_rates(gv, 1.0_dp, cache%hot(c_rho,i), divv(i), drhodt(i), curlv(i))
    if (opt%strength) gradv(:,:,i) = -gv
   endif
   a(:,i) = ai
   dedt(i) = dei
   vsig(i) = cache%hot(c_cs,i) + 1.2_dp*(visc%alpha*cache%hot(c_cs,i) + visc%beta*mumax)
  enddo
  !$omp end parallel do
 end subroutine forces_sph

 !> Particle i's pair sums over its list entries k1 .. k2: acceleration ai [cm/us^2], heating
 !! dei [cm^2/us^3] (with the hoop force and heat of curvilinear geometry), max |mu_ij|
 !! [cm/us], the velocity gradient gv [1/us] of the volumes (fused) and the count nn of pairs
 !! inside the support.
 subroutine particle_sums(i, opt, visc, cache, k1, k2, nlist, rule, ai, dei, mumax, gv, nn)
  integer, intent(in) :: i
  type(pass_options), intent(in) :: opt
  type(viscosity_params), intent(in) :: visc
  type(force_cache), intent(in) :: cache
  integer(i8), intent(in) :: k1, k2
  integer, intent(in) :: nlist(*)
  type(pair_rule), intent(in) :: rule
  real(dp), intent(out) :: ai(3), dei, mumax, gv(3,3)
  integer, intent(out) :: nn
  type(pair_block) :: pb
  ! per-pair terms: rho_i/rho_j, rho_j/rho_i, f_ij^n m_j, and each sum's increments (art:
  ! artificial stress; p: pressure and viscosity; s: stress; tjr: the radial j-side force,
  ! curvilinear)
  real(dp) :: rr(block), ir(block), fij(block), da_art(block,3), de_art(block), da_p(block,3), &
              de_p(block), da_s(block,3), de_s(block), tjr(block)
  real(dp) :: rhoi, pri, sgi(6), rj(6), sgj(6), tg(3), tj(3), prij, d(3), vol, wi, a0(3), d0, &
              hoop, qv(4)
  integer(i8) :: kb
  integer :: k, m, c, j, e, rad

  rhoi = cache%hot(c_rho,i)
  pri = cache%hot(c_prho2,i)
  sgi = 0.0_dp
  if (opt%strength) sgi = cache%srho2(:,i)
  wi = 1.0_dp
  if (opt%curvilinear) wi = cache%w(i)
  ai = 0.0_dp
  dei = 0.0_dp
  mumax = 0.0_dp
  gv = 0.0_dp
  hoop = 0.0_dp
  qv = 0.0_dp
  rad = opt%ndim
  nn = 0
  do kb = k1, k2, block
   call pack_pairs(cache, visc, rule, opt%ndim, i, kb, min(kb + block - 1, k2), nlist, pb, nn)
   m = pb%m
   if (m == 0) cycle
   ! both ratios divided out, so that j's terms (x ir) are i's (x rr) of the pair (j, i) bit
   ! for bit, and no other term of the pair divides
   do k = 1, m
    rr(k) = rhoi/cache%hot(c_rho,pb%j(k))
    ir(k) = cache%hot(c_rho,pb%j(k))/rhoi
   enddo
   if (.not. opt%volumes) then
    rr(1:m) = 1.0_dp
    ir(1:m) = 1.0_dp
   endif
   if (opt%art) call art_block_terms(cache, i, pb, rr, ir, opt%nexp, fij, da_art, de_art)
   ! pressure and viscosity (eqs. 8, 10)
   do k = 1, m
    prij = rr(k)*pri + cache%hot(c_prho2,pb%j(k))*ir(k) + pb%pij(k)
    da_p(k,1) = pb%mj(k)*prij*pb%gw(k,1)
    da_p(k,2) = pb%mj(k)*prij*pb%gw(k,2)
    da_p(k,3) = pb%mj(k)*prij*pb%gw(k,3)
    de_p(k) = pb%mj(k)*(rr(k)*pri + 0.5_dp*pb%pij(k))*(pb%dv(k,1)*pb%gw(k,1) + &
                                                       pb%dv(k,2)*pb%gw(k,2) + &
                                                       pb%dv(k,3)*pb%gw(k,3))
   enddo
   if (opt%strength) then
    do k = 1, m
     do e = 1, 6
      sgj(e) = rr(k)*sgi(e) + cache%srho2(e,pb%j(k))*ir(k)
      rj(e) = rr(k)*sgi(e)
     enddo
     da_s(k,1) = pb%mj(k)*(sgj(1)*pb%gw(k,1) + sgj(4)*pb%gw(k,2) + sgj(6)*pb%gw(k,3))
     da_s(k,2) = pb%mj(k)*(sgj(4)*pb%gw(k,1) + sgj(2)*pb%gw(k,2) + sgj(5)*pb%gw(k,3))
     da_s(k,3) = pb%mj(k)*(sgj(6)*pb%gw(k,1) + sgj(5)*pb%gw(k,2) + sgj(3)*pb%gw(k,3))
     tg(1) = rj(1)*pb%gw(k,1) + rj(4)*pb%gw(k,2) + rj(6)*pb%gw(k,3)
     tg(2) = rj(4)*pb%gw(k,1) + rj(2)*pb%gw(k,2) + rj(5)*pb%gw(k,3)
     tg(3) = rj(6)*pb%gw(k,1) + rj(5)*pb%gw(k,2) + rj(3)*pb%gw(k,3)
     de_s(k) = pb%mj(k)*(pb%dv(k,1)*tg(1) + pb%dv(k,2)*tg(2) + pb%dv(k,3)*tg(3))
    enddo
   endif
   if (opt%curvilinear) then      ! the radial j-side forces, for the hoop heat
    do k = 1, m
     j = pb%j(k)
     d = pb%gw(k,:)
     tj = -(pb%mj(k)*(cache%hot(c_prho2,j)*ir(k)))*d
     if (opt%strength) then
      sgj = cache%srho2(:,j)*ir(k)
      tj = tj + pb%mj(k)*voigt_dot(sgj, d)
     endif
     if (opt%art) then
      rj = cache%rart(:,j)*ir(k)
      tj = tj + fij(k)*voigt_dot(rj, d)
     endif
     tjr(k) = tj(rad)
    enddo
   endif
   ! the sums, in list order
   do k = 1, m
    mumax = max(mumax, pb%muabs(k))
   enddo
   if (opt%fused) then
    do k = 1, m
     vol = cache%hot(c_vol,pb%j(k))
     do c = 1, 3
      gv(:,c) = gv(:,c) + pb%dv(k,:)*(pb%gw(k,c)*vol)
     enddo
    enddo
   endif
   do k = 1, m
    if (opt%curvilinear) then
     a0 = ai
     d0 = dei
    endif
    if (opt%art) then
     ai = ai + da_art(k,:)
     dei = dei - de_art(k)
    endif
    ai = ai - da_p(k,:)
    dei = dei + de_p(k)
    if (opt%strength) then
     ai = ai + da_s(k,:)
     dei = dei - de_s(k)
    endif
    if (opt%curvilinear) then
     j = pb%j(k)
     call weigh_pair(wi, cache%w(j), cache%hot(c_x+rad-1,i), cache%hot(c_x+rad-1,j), &
                     cache%hot(c_v+rad-1,i), cache%hot(c_v+rad-1,j), rad, pb%mj(k)*pb%pij(k), &
                     pb%dx(k,:), pb%gw(k,:), tjr(k), a0, d0, ai, dei, hoop, qv)
    endif
   enddo
  enddo
  if (opt%curvilinear) call pair_hoop_force(rad, cache%hot(c_v+rad-1,i), hoop, qv, ai, dei)
 end subroutine particle_sums

end module pass2_sph
