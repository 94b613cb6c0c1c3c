!> Second pair pass of moving least squares (paper eqs. 24-31, Dilts 1999), for the whole
!! deck (method mls) or per material under method sph (mls_flag).
!!
!! With the shape-function gradients of sph_mls, g_ij = grad phi_j(x_i) (from i's
!! coefficients),
!!   m_i dv_i/dt = sum_j [ V_i sigma_i . g_ij - V_j sigma_j . g_ji ] - sum_j m_i m_j Pi_ij grad_i W_ij,
!!   de_i/dt = (1/rho_i) sigma_i : L_i + (1/2) sum_j m_j Pi_ij v_ij . grad_i W_ij,
!! V = m/rho (eq. 31: MLS is SPH with corrected volumes) and L_i the MLS velocity gradient,
!! sum_j (v_j - v_i) g_ij.  The Galerkin form -sum_k V_k sigma_k . grad phi_i(x_k), made
!! pairwise with sum_j g_ij = -g_ii (partition of unity): each pair term is antisymmetric, so
!! linear momentum is conserved to round-off, and sum_i v_i . m_i dv_i/dt =
!! -sum_i V_i sigma_i : L_i cancels the heating exactly.  The free-surface condition
!! sigma . n = 0 is the natural boundary condition of this weak form.  Under `method sph` a
!! material may choose MLS: every particle's stress then acts through its own method -- the
!! MLS pair part above for MLS particles, pass2_sph's sigma_i/(rho_i rho_j) half for SPH ones, with their
!! matching heating -- and each half is antisymmetric on its own, so momentum and energy stay
!! conserved across an interface between the two methods.  Particle i's own term is summed as
!! V_i sigma_i . (sum_j g_ij), one tensor product per particle instead of one per pair.
!!
!! Time step: an MLS particle's signal speed is multiplied by max(1, h_i sum_j |g_ij| / kappa_d),
!! the ratio of its gradient operator's row sum (a Gershgorin bound of the highest frequency) to
!! that of standard SPH inside a lattice, kappa_d / h (the run's kernel's grad_norm): ~1 or
!! below for the linear basis, up to ~2 for the quadratic one (measured: the quadratic 2D box
!! of tests/physics/test_stress_difference.py gains 12% energy at cfl 0.3 without the factor).
!! The row sums h_i sum_j |g_ij| are returned (rowsum) for sph_mls's stiffness guard, and the
!! pass may be limited to some particles (todo) when the guard changed their neighbours' bases.
!!
!! Fused mode (no Balsara switch): L_i is formed here from the g_ij of the momentum sum, after
!! the A_i pass of sph_mls, and SPH particles' velocity gradients with the volumes of eq. 11.
!!
!! The loop over a particle's neighbours runs in blocks of packed pairs, as pass2_sph's does
!! (pair_blocks' pack_pairs, the coincident pairs kept: their W_ij counts): W_ij, the shape
!! function gradients g_ij and g_ji (sph_mls's mls_shape_gradients) and each term formed
!! over the block in loops the compiler vectorises, then the sums in list order, by the same
!! operations as one pair at a time: the same bits.
module pass2_mls
 use sph_kinds, only: dp, i8, min_parallel, pair_chunk
 use kernel_cubic, only: h_power
 use pair_kernel, only: shape_values
 use pair_cache, only: force_cache, c_h, c_m, c_rho, c_prho2, c_cs, c_vol, c_p
 use pair_blocks, only: pair_block, block, pack_pairs
 use viscosity, only: viscosity_params
 use sph_artificial_stress, only: art_block_terms
 use sph_kinematics, only: velocity_rates
 use sph_mls, only: mls_shape_gradient, mls_shape_gradients, max_basis
 use damage_pairs, only: pair_rule
 use utils_tensor, only: voigt_dot, voigt_contract
 implicit none
 private
 public :: forces_mls

 !> What a particle's pair sums need of forces_mls's arguments.
 type :: pass_options
  integer :: ndim = 3, mb = 4, nexp = 4
  logical :: strength = .false., art = .false., fused = .false., volumes = .false.
 end type pass_options

contains

 !> a [cm/us^2], de/dt [cm^2/us^3] and signal speeds of n particles (eq. 31, Galerkin form).
 subroutine forces_mls(n, ndim, strength, art, nexp, visc, cache, nstart, nlist, mb, coef, &
                       mls_flag, fused, volumes, a, dedt, vsig, drhodt, divv, curlv, nneigh, &
                       gradv, rule, todo, rowsum)
  integer, intent(in) :: n, ndim
  logical, intent(in) :: strength, art   !< deviatoric stress; artificial stress
  integer, intent(in) :: nexp            !< exponent n of f_ij^n
  type(viscosity_params), intent(in) :: visc
  type(force_cache), intent(in) :: cache
  integer(i8), intent(in) :: nstart(n+1)
  integer, intent(in) :: nlist(*)
  integer, intent(in) :: mb                  !< basis size
  real(dp), intent(in) :: coef(0:3,mb,*)     !< MLS coefficients gamma_j, grad gamma_j (sph_mls),
                                             !< ghosts' included
  integer, intent(in) :: mls_flag(*)         !< 1: the particle's stress acts through MLS
  logical, intent(in) :: fused               !< L_i formed here (see above)
  logical, intent(in) :: volumes             !< SPH half in pass2_sph's pair-volume form
  real(dp), intent(out) :: a(3,n), dedt(n), vsig(n)
  real(dp), intent(inout) :: drhodt(n), divv(n), curlv(n)   !< formed when fused
  integer, intent(inout) :: nneigh(n)                        !< formed when fused
  real(dp), intent(inout) :: gradv(3,3,*)                    !< formed when fused, else read
  type(pair_rule), intent(in) :: rule    !< pairs cut by damage or broken bonds
  integer, intent(in) :: todo(:)         !< size n: only the particles with todo = 1; else all
  real(dp), intent(inout) :: rowsum(:)   !< size n: h_i sum_j |g_ij| of the MLS particles
  type(pass_options) :: opt
  real(dp) :: gv(3,3), ai(3), asd(3), gsum(3), dei, mumax, rowm, voli, hi
  logical :: mls_i
  integer :: i, nn

  opt = pass_options(ndim, mb, nexp, strength, art, fused, volumes)
  !$omp parallel do default(none) schedule(dynamic, pair_chunk) if(n >= min_parallel) &
  !$omp shared(n, opt, visc, cache, nstart, nlist, coef, mls_flag, a, dedt, vsig, drhodt) &
  !$omp shared(divv, curlv, nneigh, gradv, rule, todo, rowsum) &
  !$omp private(gv, ai, asd, gsum, dei, mumax, rowm, voli, hi, mls_i, nn)
  do i = 1, n
   if (size(todo) == n) then
    if (todo(i) /= 1) cycle
   endif
   mls_i = mls_flag(i) == 1
   call particle_sums(i, mls_i, opt, visc, cache, nstart(i), nstart(i+1) - 1, nlist, coef, &
                      mls_flag, rule, ai, dei, mumax, gv, nn, asd, gsum, rowm)
   hi = cache%hot(c_h,i)
   voli = cache%hot(c_vol,i)
   if (opt%fused) then
    nneigh(i) = nn
    call velocity_rates(gv, 1.0_dp, cache%hot(c_rho,i), divv(i), drhodt(i), curlv(i))
    if (opt%strength) gradv(:,:,i) = -gv
   endif
   if (mls_i) then
    dei = dei - cache%hot(c_p,i)*divv(i)/cache%hot(c_rho,i)
    if (opt%strength) dei = dei + voigt_contract(cache%s(:,i), gradv(:,:,i))/cache%hot(c_rho,i)
    asd = asd - (voli*cache%hot(c_p,i))*gsum
    if (opt%strength) asd = asd + voli*voigt_dot(cache%s(:,i), gsum)
   endif
   ai = ai + asd/cache%hot(c_m,i)
   a(:,i) = ai
   dedt(i) = dei
   vsig(i) = cache%hot(c_cs,i) + 1.2_dp*(visc%alpha*cache%hot(c_cs,i) + visc%beta*mumax)
   if (rowm*hi > cache%kern%grad_norm) vsig(i) = vsig(i)*(rowm*hi/cache%kern%grad_norm)
   if (size(rowsum) == n) rowsum(i) = rowm*hi
  enddo
  !$omp end parallel do
 end subroutine forces_mls

 !> Particle i's pair sums over its list entries k1 .. k2: acceleration ai [cm/us^2] less the
 !! MLS stress terms asd [g cm/us^2] (the neighbours' V_j sigma_j . g_ji), heating dei
 !! [cm^2/us^3], max |mu_ij| [cm/us], the velocity gradient gv [1/us] (fused), the count nn of
 !! pairs inside the support and, for an MLS particle (mls_i), sum_j g_ij [1/cm] and
 !! sum_j |g_ij| [1/cm].
 subroutine particle_sums(i, mls_i, opt, visc, cache, k1, k2, nlist, coef, mls_flag, rule, ai, &
                          dei, mumax, gv, nn, asd, gsum, rowm)
  integer, intent(in) :: i
  logical, intent(in) :: mls_i
  type(pass_options), intent(in) :: opt
  type(viscosity_params), intent(in) :: visc
  type(force_cache), intent(in) :: cache
  integer(i8), intent(in) :: k1, k2
  integer, intent(in) :: nlist(*)
  real(dp), intent(in) :: coef(0:3,opt%mb,*)
  integer, intent(in) :: mls_flag(*)
  type(pair_rule), intent(in) :: rule
  real(dp), intent(out) :: ai(3), dei, mumax, gv(3,3), asd(3), gsum(3), rowm
  integer, intent(out) :: nn
  type(pair_block) :: pb
  ! per pair: W_ij, g_ij (g1) and g_ji (g2), |g_ij|, the MLS stress force of j (fs), the
  ! artificial stress (da_art, de_art, with fij) and the SPH halves' frames
  real(dp) :: w(block), hd(block), g1(block,3), g2(block,3), gn(block), fs(block,3), &
              da_art(block,3), de_art(block), fij(block), rr(block), ci(0:3,max_basis)
  logical :: mls_j(block)
  real(dp) :: hi, pri, sgi(6), tg(3), dv(3), gw(3), mj, rrk, vj
  integer(i8) :: kb
  integer :: k, m, c, j

  hi = cache%hot(c_h,i)
  pri = cache%hot(c_prho2,i)
  if (mls_i) ci(:,1:opt%mb) = coef(:,:,i)
  sgi = 0.0_dp
  if (opt%strength) sgi = cache%srho2(:,i)
  ai = 0.0_dp
  asd = 0.0_dp
  rowm = 0.0_dp
  gsum = 0.0_dp
  dei = 0.0_dp
  mumax = 0.0_dp
  gv = 0.0_dp
  nn = 0
  rr = 1.0_dp                   ! the artificial stress without density ratios (art_pair_terms)
  do kb = k1, k2, block
   call pack_pairs(cache, visc, rule, opt%ndim, i, kb, min(kb + block - 1, k2), nlist, pb, nn, &
                   coincident=.true.)
   m = pb%m
   if (m == 0) cycle
   ! W_ij = sigma_d h_ij^-d f(q), as pair_kernel's pair_w
   do k = 1, m
    hd(k) = cache%kern%sigma*h_power(pb%hinv(k), opt%ndim)
   enddo
   call shape_values(cache%kern, m, pb%q, .false., w)
   do k = 1, m
    w(k) = hd(k)*w(k)
    mls_j(k) = mls_flag(pb%j(k)) == 1
   enddo
   if (mls_i) then               ! g_ij = grad phi_j(x_i) and |g_ij|
    call mls_shape_gradients(opt%mb, opt%ndim, ci, block, m, pb%dx, hi, w, pb%gw, g1)
    do k = 1, m
     gn(k) = sqrt(g1(k,1)*g1(k,1) + g1(k,2)*g1(k,2) + g1(k,3)*g1(k,3))
    enddo
   endif
   if (any(mls_j(1:m))) then     ! g_ji = grad phi_i(x_j), j's force V_j sigma_j . g_ji
    do k = 1, m
     j = pb%j(k)
     if (.not. mls_j(k)) cycle
     g2(k,:) = mls_shape_gradient(opt%mb, opt%ndim, coef(:,:,j), pb%dx(k,:)/cache%hot(c_h,j), &
                                  w(k), -pb%gw(k,:))
     fs(k,:) = (cache%hot(c_vol,j)*cache%hot(c_p,j))*g2(k,:)
    enddo
   endif
   if (opt%art) call art_block_terms(cache, i, pb, rr, rr, opt%nexp, fij, da_art, de_art)
   ! the sums, in list order
   do k = 1, m
    j = pb%j(k)
    dv = pb%dv(k,:)
    gw = pb%gw(k,:)
    mj = pb%mj(k)
    if (opt%fused .and. .not. mls_i) then
     vj = cache%hot(c_vol,j)
     do c = 1, 3
      gv(:,c) = gv(:,c) + dv*(gw(c)*vj)
     enddo
    endif
    mumax = max(mumax, pb%muabs(k))
    if (opt%art) then
     ai = ai + da_art(k,:)
     dei = dei - de_art(k)
    endif
    ! Each particle's stress acts through its own method's gradient: MLS, with
    ! g1 = grad phi_j(x_i) and g2 = grad phi_i(x_j) (force in asd), or SPH (eq. 8);
    ! either part is antisymmetric on its own, so methods may differ per material.
    if (mls_i) then
     rowm = rowm + gn(k)
     gsum = gsum + g1(k,:)                    ! sum_j g_ij: V_i sigma_i . gsum after the loop
     if (opt%fused) then                      ! L_i = sum_j (v_j - v_i) g1
      do c = 1, 3
       gv(:,c) = gv(:,c) + dv*g1(k,c)
      enddo
     endif
    else
     rrk = 1.0_dp
     if (opt%volumes) rrk = cache%hot(c_rho,i)/cache%hot(c_rho,j)
     ai = ai - (mj*rrk*pri)*gw
     dei = dei + mj*rrk*pri*(dv(1)*gw(1) + dv(2)*gw(2) + dv(3)*gw(3))
     if (opt%strength) then
      tg = voigt_dot(rrk*sgi, gw)
      ai = ai + mj*tg
      dei = dei - mj*(dv(1)*tg(1) + dv(2)*tg(2) + dv(3)*tg(3))
     endif
    endif
    if (mls_j(k)) then
     asd = asd + fs(k,:)
     if (opt%strength) asd = asd - cache%hot(c_vol,j)*voigt_dot(cache%s(:,j), g2(k,:))
    else
     rrk = 1.0_dp
     if (opt%volumes) rrk = cache%hot(c_rho,j)/cache%hot(c_rho,i)
     ai = ai - (mj*rrk*cache%hot(c_prho2,j))*gw
     if (opt%strength) ai = ai + mj*voigt_dot(rrk*cache%srho2(:,j), gw)
    endif
    ai = ai - mj*pb%pij(k)*gw
    dei = dei + mj*0.5_dp*pb%pij(k)*(dv(1)*gw(1) + dv(2)*gw(2) + dv(3)*gw(3))
   enddo
  enddo
 end subroutine particle_sums

end module pass2_mls
