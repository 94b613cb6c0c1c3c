!> First pair pass: density and velocity-field kinematics of every particle.
!!
!!  - density by summation, rho_i = sum_j m_j W_ij (paper eq. 7, self term
!!    included), or its rate for the continuity equation (eq. 1),
!!    drho_i/dt = -rho_i div v_i.  With the materials given (mat, a run of more
!!    than one material), a neighbour of another material counts with i's own
!!    mass, rho_i = sum_{j of i's material} m_j W_ij + m_i sum_{j of another} W_ij:
!!    the number-density form rho_i = m_i sum_j W_ij (Ott & Schnetter 2003,
!!    arXiv:physics/0303112; Hu & Adams 2006, J. Comput. Phys. 213, 844) across
!!    a contact of materials, eq. 7 inside one.  Eq. 7 alone smears the density
!!    jump of a contact (tungsten 19.3 against alumina 3.4 g/cm^3) over the
!!    kernel's reach: the alumina next to the tungsten starts compressed and the
!!    tungsten stretched.  For bodies of uniform masses on one lattice spacing
!!    (equal particle volumes) each particle then sums its own density exactly;
!!    the gradient volumes of the foreign neighbours are m_i/rho_i alike;
!!  - the velocity gradient, from which div v and |curl v|,
!!    d v^a / d x^b = -sum_j V_j (v_i - v_j)^a dW_ij/dx_i^b,
!!    with the particle volumes V_j = m_j/rho_j of eq. 11 when the densities
!!    are evolved (continuity), and V_j = m_j/rho_i when they are being summed
!!    in this very pass.  The volume form keeps the rate right across a
!!    density jump (a contact between unequal masses), where sum_j m_j ...
!!    would let the heavy side drive the light side's density;
!!  - with strength (ng = n), the full velocity gradient L(a,b) = dv^a/dx^b
!!    of each particle with the volumes V_j = m_j/rho_j of eq. 11, from which
!!    the strain rate (eq. 11) and rotation rate (eq. 14) are its symmetric
!!    and antisymmetric parts.  With summation density, rho_j is the density
!!    on entry (the previous summation), since this pass overwrites it.  A
!!    hydrodynamics-only call (ng = 1) neither forms nor stores it.
!!  - renormalised (stress-difference method, nb = n): the correction matrices
!!    B_i of Randles & Libersky (1996) (sph_renormalise), with the volumes
!!    V_j = m_j/rho_j (rho on entry), and then div v, |curl v|, the density
!!    rate and dv/dx from the corrected gradient, exact for linear velocity
!!    fields also at free surfaces.  Without it (nb = 1) no matrix is formed.
!! W_ij and grad_i W_ij are the run's kernel of a pair (pair_kernel), at h_ij = (h_i + h_j)/2.
module sph_kinematics
 use sph_kinds, only: dp, i8, min_parallel, pair_chunk
 use pair_kernel, only: pair_kernel_t, pair_h, pair_inside, shape_values, self_w
 use kernel_cubic, only: h_power
 use pair_blocks, only: block
 use sph_renormalise, only: correction_matrix, apply_correction
 use bnd_ghosts, only: ghost_list, ghost_columns, ghost_int_columns
 use damage_pairs, only: pair_rule, pair_cut
 implicit none
 private
 public :: kinematics, velocity_rates, pack_kinematics, kinematics_block
 ! Rows of the pass's neighbour data: position, velocity, h, mass (summation) or volume
 ! (continuity), and 1/rho on entry (when the gradient needs other volumes than the sum).
 integer, parameter :: k_x = 1, k_v = 4, k_h = 7, k_mv = 8, k_rinv = 9

 !> The pairs (i, j_k), k = 1 .. m, of a block of i's neighbour list inside the support and
 !! kept by the pair rule (r = 0 included), with W_ij and grad_i W_ij, as pass 2's blocks
 !! (pair_blocks) hold theirs: formed in branch-free loops by the operations of pair_kernel's
 !! pair_w_gradient, so the same bits as one pair at a time.
 type :: kinematics_block
  integer :: m = 0                      !< pairs packed
  integer :: j(block)                   !< neighbour j
  real(dp) :: dx(block,3)               !< x_ij [cm]
  real(dp) :: r2(block)                 !< r_ij^2 [cm^2]
  real(dp) :: hij(block)                !< h_ij [cm]
  real(dp) :: w(block)                  !< W_ij [cm^-d]
  real(dp) :: gw(block,3)               !< grad_i W_ij [cm^-(d+1)]
 end type kinematics_block

contains

 !> Density (eq. 7) or its rate (eq. 1), div v, |curl v|, (strength) dv/dx (eq. 11), (nb = n) B_i.
 subroutine kinematics(kc, n, ndim, ng, nb, x, v, h, m, nstart, nlist, ghosts, summation, rho, &
                       drhodt, divv, curlv, nneigh, gradv, bmat, rule, mat)
  type(pair_kernel_t), intent(in) :: kc  !< the run's kernel
  integer, intent(in) :: n, ndim, ng   !< ng = n with strength, else 1 (gradv unused)
  integer, intent(in) :: nb            !< nb = n: renormalise (bmat formed), else 1 (unused)
  real(dp), intent(in) :: x(3,n), v(3,n), h(n), m(n)
  integer(i8), intent(in) :: nstart(n+1)
  integer, intent(in) :: nlist(*)
  type(ghost_list), intent(in) :: ghosts    !< ghosts: neighbours n+1 .. n+ghosts%n
  logical, intent(in) :: summation          !< .true.: rho from eq. 7; .false.: keep rho
  real(dp), intent(inout) :: rho(n)         !< density [g/cm^3]
  real(dp), intent(out) :: drhodt(n), divv(n), curlv(n)
  integer, intent(out) :: nneigh(n)         !< neighbours inside the support
  real(dp), intent(out) :: gradv(3,3,ng)    !< velocity gradient dv^a/dx^b [1/us] (ng = n)
  real(dp), intent(out) :: bmat(3,3,nb)     !< correction matrices B_i [1] (nb = n)
  type(pair_rule), intent(in) :: rule       !< pairs cut by damage or broken bonds
  integer, intent(in), optional :: mat(n)   !< materials: summation across contacts (above)
  real(dp) :: dv(3), gw(3), gs(3), gv(3,3), gl(3,3), gm(3,3), gc(3,3), bi(3,3), gvol(3), &
              mj, ms, wsum, rhoi
  real(dp), allocatable :: hot(:,:)
  integer, allocatable :: matg(:)
  type(kinematics_block) :: pb
  logical :: with_grad, own_volumes, renorm, by_material
  integer(i8) :: kb
  integer :: i, j, k, a, nn

  with_grad = ng == n
  renorm = nb == n .and. n > 0
  ! gradient volumes m_j/rho_j differ from the sums'
  own_volumes = (with_grad .or. renorm) .and. summation
  ! What the pair loop reads of a neighbour, packed contiguously.
  allocate(hot(merge(k_rinv, k_mv, own_volumes),n+ghosts%n))
  !$omp parallel do default(none) schedule(static) if(n >= min_parallel) &
  !$omp shared(h, hot, m, n, own_volumes, rho, summation, v, x)
  do i = 1, n
   hot(k_x:k_x+2,i) = x(:,i)
   hot(k_v:k_v+2,i) = v(:,i)
   hot(k_h,i) = h(i)
   hot(k_mv,i) = m(i)
   if (.not. summation) hot(k_mv,i) = m(i)/rho(i)   ! volume; the sum wsum is then unused
   if (own_volumes) hot(k_rinv,i) = 1.0_dp/rho(i)    ! density on entry, for V_j = m_j/rho_j
  enddo
  !$omp end parallel do
  call ghost_columns(ghosts, n, hot, [k_x], [k_v])
  by_material = summation .and. present(mat)
  if (by_material) then                      ! the materials of the neighbours, ghosts included
   allocate(matg(n+ghosts%n))
   matg(1:n) = mat
   call ghost_int_columns(ghosts, n, matg)
  else
   allocate(matg(1))
  endif
  !$omp parallel do default(none) schedule(dynamic, pair_chunk) if(n >= min_parallel) &
  !$omp private(j,k,kb,a,nn,mj,ms,gs,dv,gw,gv,gl,gm,gc,bi,gvol,wsum,rhoi,pb) &
  !$omp shared(bmat, curlv, divv, drhodt, gradv, h, hot, kc, m, n, ndim, nneigh, nlist, nstart) &
  !$omp shared(own_volumes, renorm, rho, summation, v, with_grad, rule, by_material, matg)
  do i = 1, n
   wsum = m(i)*self_w(kc, h(i))
   gv = 0.0_dp
   gl = 0.0_dp
   gm = 0.0_dp
   nn = 0
   do kb = nstart(i), nstart(i+1) - 1, block
    call pack_kinematics(kc, rule, i, kb, min(kb + block - 1, nstart(i+1) - 1), nlist, hot, pb)
    nn = nn + pb%m
    do k = 1, pb%m
     j = pb%j(k)
     mj = hot(k_mv,j)
     ms = mj                                        ! the mass (or volume) of the sums
     if (by_material) then
      if (matg(j) /= matg(i)) ms = m(i)             ! another material: its number density
     endif
     wsum = wsum + ms*pb%w(k)
     if (pb%r2(k) <= 0.0_dp) cycle
     gs = pb%gw(k,:)*ms
     gw = pb%gw(k,:)*mj
     dv = v(:,i) - hot(k_v:k_v+2,j)
     do a = 1, 3
      gv(:,a) = gv(:,a) + dv*gs(a)
     enddo
     if (own_volumes) then
      do a = 1, 3
       gl(:,a) = gl(:,a) + dv*(gw(a)*hot(k_rinv,j))
      enddo
     endif
     if (renorm) then
      gvol = gw
      if (own_volumes) gvol = gw*hot(k_rinv,j)      ! V_j grad_i W_ij
      do a = 1, 3
       gm(:,a) = gm(:,a) - gvol*pb%dx(k,a)
      enddo
     endif
    enddo
   enddo
   nneigh(i) = nn
   if (summation) then
    rho(i) = wsum
    rhoi = 1.0_dp/rho(i)          ! volumes m_j/rho_i
   else
    rhoi = 1.0_dp                 ! volumes m_j/rho_j already in the sums
   endif
   if (renorm) then
    bi = correction_matrix(gm, ndim, nn)
    bmat(:,:,i) = bi
    if (own_volumes) then
     gc = apply_correction(gl, bi)
    else
     gc = apply_correction(gv, bi)
    endif
    call velocity_rates(gc, 1.0_dp, rho(i), divv(i), drhodt(i), curlv(i))
    if (with_grad) gradv(:,:,i) = -gc
    cycle
   endif
   call velocity_rates(gv, rhoi, rho(i), divv(i), drhodt(i), curlv(i))
   if (own_volumes) then
    gradv(:,:,i) = -gl
   elseif (with_grad) then
    gradv(:,:,i) = -gv
   endif
  enddo
  !$omp end parallel do
 end subroutine kinematics

 !> The pairs of particle i's list entries kb .. ke (at most `block`) inside the support and
 !! not cut by the rule, packed into pb with W_ij and grad_i W_ij (pair_kernel's
 !! pair_w_gradient, its operations in the same order: the same bits; 1/r = 0 at r = 0).
 subroutine pack_kinematics(kc, rule, i, kb, ke, nlist, hot, pb)
  type(pair_kernel_t), intent(in) :: kc
  type(pair_rule), intent(in) :: rule
  integer, intent(in) :: i
  integer(i8), intent(in) :: kb, ke
  integer, intent(in) :: nlist(*)
  real(dp), intent(in) :: hot(:,:)         !< the pass's neighbour rows (k_x, k_h, ...)
  type(kinematics_block), intent(inout) :: pb
  real(dp) :: xi(3), hi, hinv(block), rinv(block), hd(block), q(block), f(block), df(block)
  logical :: inside(block)
  integer :: k, m, nb, j, c

  xi = hot(k_x:k_x+2,i)
  hi = hot(k_h,i)
  nb = int(ke - kb) + 1
  do k = 1, nb
   j = nlist(kb + k - 1)
   pb%j(k) = j
   pb%dx(k,1) = xi(1) - hot(k_x,j)
   pb%dx(k,2) = xi(2) - hot(k_x+1,j)
   pb%dx(k,3) = xi(3) - hot(k_x+2,j)
   pb%r2(k) = pb%dx(k,1)*pb%dx(k,1) + pb%dx(k,2)*pb%dx(k,2) + pb%dx(k,3)*pb%dx(k,3)
   pb%hij(k) = pair_h(hi, hot(k_h,j))
   inside(k) = pair_inside(kc, pb%r2(k), pb%hij(k))
  enddo
  if (rule%active) then
   do k = 1, nb
    if (inside(k)) inside(k) = .not. pair_cut(rule, i, pb%j(k), huge(1.0_dp))
   enddo
  endif
  m = 0                                     ! packed in place, in list order
  do k = 1, nb
   pb%j(m+1) = pb%j(k)
   pb%dx(m+1,:) = pb%dx(k,:)
   pb%r2(m+1) = pb%r2(k)
   pb%hij(m+1) = pb%hij(k)
   m = m + merge(1, 0, inside(k))
  enddo
  pb%m = m
  if (m == 0) return
  do k = 1, m
   hinv(k) = 1.0_dp/pb%hij(k)
   rinv(k) = merge(1.0_dp/sqrt(pb%r2(k)), 0.0_dp, pb%r2(k) > 0.0_dp)
   hd(k) = kc%sigma*h_power(hinv(k), kc%ndim)
   q(k) = pb%r2(k)*rinv(k)*hinv(k)
  enddo
  call shape_values(kc, m, q, .false., f)
  call shape_values(kc, m, q, .true., df)
  do k = 1, m
   pb%w(k) = hd(k)*f(k)
  enddo
  do c = 1, 3
   do k = 1, m
    pb%gw(k,c) = pb%dx(k,c)*(hd(k)*hinv(k)*df(k)*rinv(k))
   enddo
  enddo
 end subroutine pack_kinematics

 !> div v, drho/dt = -rho div v (eq. 1) and |curl v| from the pair sum
 !! gv(a,b) = sum_j w_j (v_i - v_j)^a dW_ij/dx_i^b, whose volumes are w_j scale.
 pure subroutine velocity_rates(gv, scale, rho, divv, drhodt, curlv)
  real(dp), intent(in) :: gv(3,3), scale, rho
  real(dp), intent(out) :: divv, drhodt, curlv
  real(dp) :: curl(3)
  divv = -(gv(1,1) + gv(2,2) + gv(3,3))*scale
  drhodt = -rho*divv
  curl(1) = gv(3,2) - gv(2,3)
  curl(2) = gv(1,3) - gv(3,1)
  curl(3) = gv(2,1) - gv(1,2)
  curlv = sqrt(curl(1)**2 + curl(2)**2 + curl(3)**2)*scale
 end subroutine velocity_rates

end module sph_kinematics
