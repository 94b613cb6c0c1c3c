!> The first pair pass of the MLS method (paper eqs. 24-31; the shape functions are sph_mls's):
!! per particle one walk of its list packs the pairs inside the support, from which the moment
!! matrix A_i and grad A_i (eq. 27), gamma_i and grad gamma_i with the fallback in order and the
!! stiffness guard, the summation density (eq. 7) and the velocity gradient L_i follow.
module sph_mls_kinematics
 use sph_kinds, only: dp, i8, min_parallel, pair_chunk
 use pair_kernel, only: pair_kernel_t, self_w
 use pair_blocks, only: block
 use sph_kinematics, only: velocity_rates, pack_kinematics, kinematics_block
 use bnd_ghosts, only: ghost_list, ghost_columns
 use damage_pairs, only: pair_rule
 use sph_mls, only: basis, mls_coefficients, mls_shape_gradients, max_basis, stiffness_max
 implicit none
 private
 public :: mls_kinematics


 !> A particle's pairs inside the support, as pass 1 keeps them for its sums (support_pairs).
 type :: walk_pairs
  real(dp), allocatable :: dx(:,:)      !< x_ij [cm] (pair, 3)
  real(dp), allocatable :: w(:)         !< W_ij [cm^-d]
  real(dp), allocatable :: gw(:,:)      !< grad_i W_ij [cm^-(d+1)] (pair, 3)
  real(dp), allocatable :: g(:,:)       !< scratch: grad phi_j(x_i) [1/cm] (pair, 3)
  integer, allocatable :: j(:)          !< neighbour j
 end type walk_pairs

contains

 !> First pair pass of the MLS method: A_i and its inverse, density (eq. 7), (rates) L_i, div v, |curl v|.
 !! L_i(a,b) = sum_j (v_j - v_i)^a dphi_j(x_i)/dx^b, exact for linear velocity fields.
 !! Without rates the force pass forms L_i itself (pass2_*, fused mode).  Only the
 !! particles with flag = 1 are treated (the others keep what sph_kinematics gave them);
 !! summation density needs every particle flagged.  W_ij: the run's kernel (pair_kernel).
 !! One walk of i's list packs the pairs that count into a per-thread buffer (support_pairs:
 !! x_ij, W_ij, grad_i W_ij, j, by SPH pass 1's packing), which the sums of A_i
 !! (moment_sums), the stiffness guard and L_i (mls_shape_gradients) read.
 subroutine mls_kinematics(kc, n, ndim, order, mb, ng, x, v, h, m, nstart, nlist, gl, flag, &
                           summation, rates, rho, drhodt, divv, curlv, nneigh, gradv, coef, used, &
                           rule, guard)
  type(pair_kernel_t), intent(in) :: kc       !< the run's kernel
  integer, intent(in) :: n, ndim, order, mb   !< requested basis order and its size
  integer, intent(in) :: ng                   !< ng = n: store L_i in gradv (strength), else 1
  logical, intent(in) :: rates                !< also form L_i, div v, drho/dt, |curl v|
  real(dp), intent(in) :: x(3,n), v(3,n), h(n), m(n)
  integer(i8), intent(in) :: nstart(n+1)
  integer, intent(in) :: nlist(*)
  type(ghost_list), intent(in) :: gl          !< ghosts: neighbours n+1 .. n+gl%n
  integer, intent(in) :: flag(n)              !< 1: particle i uses MLS
  logical, intent(in) :: summation            !< .true.: rho from eq. 7; .false.: keep rho
  real(dp), intent(inout) :: rho(n)           !< density [g/cm^3]
  real(dp), intent(inout) :: drhodt(n), divv(n), curlv(n)   !< set for flagged particles
  integer, intent(inout) :: nneigh(n)
  real(dp), intent(inout) :: gradv(3,3,ng)    !< L_i = dv^a/dx^b [1/us] (ng = n)
  real(dp), intent(inout) :: coef(0:3,mb,n)   !< gamma_i, grad gamma_i [1, 1/cm]
  integer, intent(inout) :: used(n)           !< basis order used per particle
  type(pair_rule), intent(in) :: rule         !< pairs cut by damage or broken bonds
  logical, intent(in) :: guard                !< apply the stiffness guard (else the caller does)
  real(dp) :: amat(max_basis,max_basis), damat(3,max_basis,max_basis), lv(3,3), dv(3), wsum, &
              kappa, rowsum
  real(dp), allocatable :: hot(:,:)
  type(walk_pairs) :: wp
  integer :: i, k, b, nn, maxn

  kappa = kc%grad_norm
  ! What the pair loops read of a neighbour (rows x, v, h, m), with the ghosts' columns.
  allocate(hot(8,n+gl%n))
  hot(1:3,1:n) = x
  hot(4:6,1:n) = v
  hot(7,1:n) = h
  hot(8,1:n) = m
  call ghost_columns(gl, n, hot, [1], [4])
  maxn = 0
  if (n > 0) maxn = int(maxval(nstart(2:n+1) - nstart(1:n)))
  !$omp parallel default(none) if(n >= min_parallel) &
  !$omp private(i,k,b,nn,amat,damat,lv,dv,wsum,rowsum,wp) &
  !$omp shared(coef, curlv, divv, drhodt, flag, gradv, h, hot, kc, mb, n, ndim, ng, nneigh) &
  !$omp shared(m, nstart, nlist, order, rates, rho, summation, used, v, x, rule, kappa, maxn) &
  !$omp shared(guard)
  allocate(wp%dx(maxn,3), wp%w(maxn), wp%gw(maxn,3), wp%g(maxn,3), wp%j(maxn))
  !$omp do schedule(dynamic, pair_chunk)
  do i = 1, n
   if (flag(i) /= 1) cycle
   call support_pairs(kc, rule, i, hot, nstart, nlist, wp, nn)
   select case (mb)        ! the basis size as a constant where it is common: 1.13 times faster
   case (4)
    call moment_sums(kc, ndim, 4, h(i), m(i), hot, wp, nn, amat, damat, wsum)
   case (3)
    call moment_sums(kc, ndim, 3, h(i), m(i), hot, wp, nn, amat, damat, wsum)
   case default
    call moment_sums(kc, ndim, mb, h(i), m(i), hot, wp, nn, amat, damat, wsum)
   end select
   nneigh(i) = nn
   call mls_coefficients(ndim, order, mb, nn + 1, h(i), amat, damat, coef(:,:,i), used(i))
   ! Stiffness guard: a basis whose gradient operator is stiffer than stiffness_max times
   ! standard SPH's (an ill-conditioned fit, as in debris) gives way to the next lower order.
   do while (guard .and. used(i) >= 1)
    call mls_shape_gradients(mb, ndim, coef(:,:,i), maxn, nn, wp%dx, h(i), wp%w, wp%gw, wp%g)
    rowsum = 0.0_dp
    do k = 1, nn
     rowsum = rowsum + sqrt(wp%g(k,1)*wp%g(k,1) + wp%g(k,2)*wp%g(k,2) + wp%g(k,3)*wp%g(k,3))
    enddo
    if (rowsum*h(i) <= stiffness_max(used(i))*kappa) exit
    call mls_coefficients(ndim, used(i) - 1, mb, nn + 1, h(i), amat, damat, coef(:,:,i), &
                          used(i))
   enddo
   if (summation) rho(i) = wsum
   if (.not. rates) cycle
   ! Velocity gradient with the MLS shape-function gradients.
   call mls_shape_gradients(mb, ndim, coef(:,:,i), maxn, nn, wp%dx, h(i), wp%w, wp%gw, wp%g)
   lv = 0.0_dp
   do k = 1, nn
    dv = hot(4:6,wp%j(k)) - v(:,i)
    do b = 1, 3
     lv(:,b) = lv(:,b) + dv*wp%g(k,b)
    enddo
   enddo
   call velocity_rates(-lv, 1.0_dp, rho(i), divv(i), drhodt(i), curlv(i))
   if (ng == n) gradv(:,:,i) = lv
  enddo
  !$omp end do
  deallocate(wp%dx, wp%w, wp%gw, wp%g, wp%j)
  !$omp end parallel
 end subroutine mls_kinematics

 !> The pairs of particle i that enter its MLS sums (inside the support, not cut by damage or
 !! contact; the coincident ones included), k = 1 .. nn in list order, into wp: x_ij [cm],
 !! W_ij [cm^-d], grad_i W_ij [cm^-(d+1)] and j, block by block as pass 1 of SPH packs them
 !! (sph_kinematics' pack_kinematics: the kernel in vectorised loops).
 subroutine support_pairs(kc, rule, i, hot, nstart, nlist, wp, nn)
  type(pair_kernel_t), intent(in) :: kc
  type(pair_rule), intent(in) :: rule
  integer, intent(in) :: i
  real(dp), intent(in) :: hot(:,:)                    !< rows x, v, h, m (mls_kinematics)
  integer(i8), intent(in) :: nstart(*)
  integer, intent(in) :: nlist(*)
  type(walk_pairs), intent(inout) :: wp
  integer, intent(out) :: nn
  type(kinematics_block) :: pb
  integer(i8) :: kb
  integer :: m

  nn = 0
  do kb = nstart(i), nstart(i+1) - 1, block
   call pack_kinematics(kc, rule, i, kb, min(kb + block - 1, nstart(i+1) - 1), nlist, hot, pb)
   m = pb%m
   wp%dx(nn+1:nn+m,:) = pb%dx(1:m,:)
   wp%w(nn+1:nn+m) = pb%w(1:m)
   wp%gw(nn+1:nn+m,:) = pb%gw(1:m,:)
   wp%j(nn+1:nn+m) = pb%j(1:m)
   nn = nn + m
  enddo
 end subroutine support_pairs

 !> A_i = sum_j W_ij p_j p_j^T (eq. 27, the self term W(0) e_1 e_1^T included), grad_i A_i and the
 !! density sum m_i W(0) + sum_j m_j W_ij [g/cm^3] of particle i over its nn pairs in wp
 !! (support_pairs), in list order.  The linear basis (in 1D, 2D and 3D) is summed by
 !! linear_moments, unrolled: 1.2 times faster than the general loops, with the same
 !! operations in the same order.
 subroutine moment_sums(kc, ndim, mb, hi, mi, hot, wp, nn, amat, damat, wsum)
  type(pair_kernel_t), intent(in) :: kc
  integer, intent(in) :: ndim, mb, nn
  real(dp), intent(in) :: hi, mi             !< h_i [cm], m_i [g]
  real(dp), intent(in) :: hot(:,:)            !< neighbours' rows x, v, h, m (mls_kinematics)
  type(walk_pairs), intent(in) :: wp
  real(dp), intent(out) :: amat(max_basis,max_basis), damat(3,max_basis,max_basis), wsum
  real(dp) :: xi(3), p(max_basis), w, gw(3), w0, am(10), dam(3,10)   ! (linear_moments)
  integer :: l, a, b, t
  logical :: linear

  linear = mb == 1 + ndim
  w0 = self_w(kc, hi)
  amat(1:mb,1:mb) = 0.0_dp
  damat(:,1:mb,1:mb) = 0.0_dp
  amat(1,1) = w0
  wsum = mi*w0
  am = 0.0_dp
  am(1) = w0
  dam = 0.0_dp
  do l = 1, nn
   w = wp%w(l)
   gw = wp%gw(l,:)
   wsum = wsum + hot(8,wp%j(l))*w
   xi = -wp%dx(l,:)/hi
   if (linear) then
    call linear_moments(w, gw, xi, am, dam)
    cycle
   endif
   call basis(ndim, mb, xi, p)
   do b = 1, mb
    do a = 1, b
     amat(a,b) = amat(a,b) + w*p(a)*p(b)
     damat(:,a,b) = damat(:,a,b) + gw*(p(a)*p(b))
    enddo
   enddo
  enddo
  if (linear) then
   t = 0
   do b = 1, mb
    do a = 1, b
     t = t + 1
     amat(a,b) = am(t)
     damat(:,a,b) = dam(:,t)
    enddo
   enddo
  endif
  do b = 1, mb
   do a = b + 1, mb
    amat(a,b) = amat(b,a)
    damat(:,a,b) = damat(:,b,a)
   enddo
  enddo
 end subroutine moment_sums

 !> One pair's terms W_ij p_a p_b of A_i and grad_i W_ij p_a p_b of grad A_i, a <= b, for the linear
 !! basis p = (1, xi) of 3D (xi_j [1], W_ij [cm^-d], grad_i W_ij [cm^-(d+1)]), added to the packed
 !! upper triangle am, dam (entry t = a + b (b - 1)/2; in 2D and 1D its leading 6 and 3 entries).
 pure subroutine linear_moments(w, gw, xi, am, dam)
  real(dp), intent(in) :: w, gw(3), xi(3)
  real(dp), intent(inout) :: am(10), dam(3,10)
  real(dp) :: wx, wy, wz, q(10)
  wx = w*xi(1)
  wy = w*xi(2)
  wz = w*xi(3)
  am(1) = am(1) + w
  am(2) = am(2) + wx
  am(3) = am(3) + wx*xi(1)
  am(4) = am(4) + wy
  am(5) = am(5) + wx*xi(2)
  am(6) = am(6) + wy*xi(2)
  am(7) = am(7) + wz
  am(8) = am(8) + wx*xi(3)
  am(9) = am(9) + wy*xi(3)
  am(10) = am(10) + wz*xi(3)
  q(1) = 1.0_dp
  q(2) = xi(1)
  q(3) = xi(1)*xi(1)
  q(4) = xi(2)
  q(5) = xi(1)*xi(2)
  q(6) = xi(2)*xi(2)
  q(7) = xi(3)
  q(8) = xi(1)*xi(3)
  q(9) = xi(2)*xi(3)
  q(10) = xi(3)*xi(3)
  dam(:,1) = dam(:,1) + gw
  dam(:,2) = dam(:,2) + gw*q(2)
  dam(:,3) = dam(:,3) + gw*q(3)
  dam(:,4) = dam(:,4) + gw*q(4)
  dam(:,5) = dam(:,5) + gw*q(5)
  dam(:,6) = dam(:,6) + gw*q(6)
  dam(:,7) = dam(:,7) + gw*q(7)
  dam(:,8) = dam(:,8) + gw*q(8)
  dam(:,9) = dam(:,9) + gw*q(9)
  dam(:,10) = dam(:,10) + gw*q(10)
 end subroutine linear_moments

end module sph_mls_kinematics
