!> Moving-least-squares (MLS) shape functions (paper eqs. 24-31; Lancaster &
!! Salkauskas 1981, Dilts 1999 "Moving-least-squares-particle hydrodynamics I",
!! Int. J. Numer. Meth. Engng 44, 1115); the first pair pass that forms them is
!! pass1_mls.f90 (sph_mls_kinematics).
!!
!! The shape function of neighbour j at particle i (eq. 25),
!!   phi_j(x_i) = W_ij p_i^T A_i^(-1) p_j,   A_i = sum_j W_ij p_j p_j^T  (eq. 27),
!! the sums running over i's neighbours inside the support and i itself, with
!! the polynomial basis p (eq. 26) of order 0 ({1}, eq. 28: Shepard, eq. 30),
!! 1 ({1, x, y, z}, eq. 29) or 2 (the linear terms and all products x^a x^b).
!! The basis is written in i's own frame, xi = (x - x_i)/h_i: the shape
!! functions do not depend on an affine change of basis, and the scaled frame
!! keeps A_i of order one, so that its condition number means something.
!! Then p_i = p(0) = e_1, and with gamma_i = A_i^(-1) e_1,
!!   phi_j(x_i) = W_ij gamma_i . p(xi_j),
!!   grad phi_j(x_i) = grad_i W_ij gamma_i . p(xi_j) + W_ij (grad gamma_i) . p(xi_j),
!!   A_i grad_a gamma_i = grad_a p(0) - (grad_a A_i) gamma_i,
!!   grad_a A_i = sum_j grad_i^a W_ij p_j p_j^T,  grad_a p(0) = e_(1+a)/h_i,
!! the exact derivative of the MLS interpolant with h_ij held fixed, so the
!! shape functions of order k reproduce every polynomial of degree <= k and
!! its gradient exactly (to round-off), at free surfaces too.  Per particle
!! the core keeps only coef(0,:) = gamma_i and coef(1:3,:) = grad gamma_i
!! (4 x basis size numbers); any neighbour's phi and grad phi follow from them.
!!
!! Solve and fallback: A_i (at most 10 x 10) is inverted by Gauss-Jordan
!! elimination with partial pivoting.  When particle i has fewer support
!! points (itself included) than basis functions, when a pivot vanishes
!! (relative to the largest entry) or when the condition number
!! ||A||_1 ||A^-1||_1 exceeds cond_max = 1e7, the next lower order is used:
!! quadratic -> linear -> Shepard (order 0, A_i = sum_j W_ij > 0 always).
!! So does a basis whose gradient operator is too stiff for the time step: when
!! h_i sum_j |grad phi_j(x_i)| exceeds stiffness_max times kappa_d (standard SPH's
!! row sum inside a lattice, the kernel's gradient norm; 1.75 for the linear basis,
!! 4.5 for the quadratic, 1.35 times their worst lattice values, at edges and corners).  Such fits (a particle with a
!! few neighbours on a near-line, in debris) would make pass2_mls's Courant factor
!! cut the whole run's step (measured: 16.7 times SPH's step count on
!! decks/disc_impact_2d.deck at dx = 0.02 cm with the linear basis).
!! The lower order's moment matrix is the leading block of the higher one's,
!! so no second sum is needed.  The order each particle got is returned.  The guard
!! may be left to the caller (guard = .false.): step_derivs.f90 then takes the row sums
!! of the force pass, which are the same numbers, and repeats both passes for the few
!! particles that fail it and their neighbours.
module sph_mls
 use sph_kinds, only: dp, i8, min_parallel, pair_chunk
 use pair_kernel, only: pair_kernel_t, pair_h, pair_inside, pair_w_gradient, self_w
 use pair_blocks, only: block
 use bnd_ghosts, only: ghost_list
 implicit none
 private
 public :: basis_size, basis, mls_coefficients, mls_shape_gradient, mls_shape_gradients, &
           mls_shape_sums, mls_ghost_coefficients

 real(dp), parameter, public :: cond_max = 1.0e7_dp     !< condition-number guard of A_i
 real(dp), parameter :: pivot_tol = 1.0e-13_dp          !< vanishing pivot, relative
 !> Stiffness guard of the linear and quadratic bases: the largest row sum h_i sum_j |g_ij| of
 !! the gradient operator over kappa_d (the kernel's gradient norm), 1.35 times its worst lattice value.
 real(dp), parameter, public :: stiffness_max(2) = [1.75_dp, 4.5_dp]
 !> Largest basis (quadratic in 3D).  Local arrays have this fixed size: arrays sized
 !! by a dummy argument would be heap-allocated by gfortran at every call of the pair loops.
 integer, parameter, public :: max_basis = 10

contains

 !> Number of basis functions of order 0, 1 or 2 in ndim dimensions (eqs. 26, 28, 29).
 pure integer function basis_size(ndim, order)
  integer, intent(in) :: ndim, order
  select case (order)
  case (0)
   basis_size = 1
  case (1)
   basis_size = 1 + ndim
  case default
   basis_size = 1 + ndim + ndim*(ndim + 1)/2
  end select
 end function basis_size

 !> Basis vector p(xi) (eq. 26) of mb functions: 1, xi_a, then xi_a xi_b (a <= b).
 pure subroutine basis(ndim, mb, xi, p)
  integer, intent(in) :: ndim, mb
  real(dp), intent(in) :: xi(3)
  real(dp), intent(out) :: p(max_basis)   !< entries 1..mb set
  integer :: a, b, k
  p(1) = 1.0_dp
  if (mb == 1) return
  p(2:4) = xi      ! fixed length (a copy of ndim entries becomes a memmove call); the
  k = 1 + ndim     ! entries past 1 + ndim are overwritten below or unused
  do a = 1, ndim
   do b = a, ndim
    if (k == mb) return
    k = k + 1
    p(k) = xi(a)*xi(b)
   enddo
  enddo
 end subroutine basis

 !> Gradient of phi_j at x_i (eq. 25) from i's coefficients, xi_j, W_ij and grad_i W_ij.
 pure function mls_shape_gradient(mb, ndim, coef, xi, w, gw) result(gphi)
  integer, intent(in) :: mb, ndim
  real(dp), intent(in) :: coef(0:3,mb), xi(3), w, gw(3)
  real(dp) :: gphi(3)
  real(dp) :: p(max_basis), c(0:3)
  integer :: k
  call basis(ndim, mb, xi, p)
  c = coef(:,1)
  do k = 2, mb
   c = c + coef(:,k)*p(k)
  enddo
  gphi = gw*c(0) + w*c(1:3)
 end function mls_shape_gradient

 !> Gradients g(k,:) = grad phi_j(x_i) [1/cm] (eq. 25) of m pairs (i, j_k) of particle i, from
 !! its coefficients ci, x_ij (dx(k,:)) [cm], h_i [cm], W_ij (w) [cm^-d] and grad_i W_ij (gw)
 !! [cm^-(d+1)], each as mls_shape_gradient forms it: the basis functions outer, the pairs
 !! inner (in chunks of `block`, so that the scratch has a fixed size), loops the compiler
 !! vectorises, each pair's sums in the same order (the same bits).
 pure subroutine mls_shape_gradients(mb, ndim, ci, ld, m, dx, hi, w, gw, g)
  integer, intent(in) :: mb, ndim, ld, m       !< basis size; leading dimension; pairs
  real(dp), intent(in) :: ci(0:3,mb)           !< gamma_i, grad gamma_i [1, 1/cm]
  real(dp), intent(in) :: dx(ld,3), hi, w(m), gw(ld,3)
  real(dp), intent(out) :: g(ld,3)
  real(dp) :: xi(block,3), c(block,0:3)
  integer :: k, a, b, t, d, k0, mc
  do k0 = 0, m - 1, block
   mc = min(block, m - k0)
   do a = 1, 3
    do k = 1, mc
     xi(k,a) = -dx(k0+k,a)/hi
    enddo
   enddo
   do d = 0, 3
    c(1:mc,d) = ci(d,1)
   enddo
   t = 1                   ! basis function t: 1, xi_a, then xi_a xi_b (a <= b), as basis
   do a = 1, ndim
    if (t == mb) exit
    t = t + 1
    do d = 0, 3
     do k = 1, mc
      c(k,d) = c(k,d) + ci(d,t)*xi(k,a)
     enddo
    enddo
   enddo
   do a = 1, ndim
    do b = a, ndim
     if (t == mb) exit
     t = t + 1
     do d = 0, 3
      do k = 1, mc
       c(k,d) = c(k,d) + ci(d,t)*(xi(k,a)*xi(k,b))
      enddo
     enddo
    enddo
   enddo
   do a = 1, 3
    do k = 1, mc
     g(k0+k,a) = gw(k0+k,a)*c(k,0) + w(k0+k)*c(k,a)
    enddo
   enddo
  enddo
 end subroutine mls_shape_gradients

 !> gamma_i and grad gamma_i (eqs. 25, 27) from A_i and grad A_i, falling back in order.
 pure subroutine mls_coefficients(ndim, order, mb, npts, hi, amat, damat, coef, used)
  integer, intent(in) :: ndim, order, mb, npts   !< requested order; its basis size; support points
  real(dp), intent(in) :: hi                     !< frame scale h_i [cm]
  real(dp), intent(in) :: amat(max_basis,max_basis), damat(3,max_basis,max_basis)  !< (1:mb)
  real(dp), intent(out) :: coef(0:3,mb)
  integer, intent(out) :: used                   !< order actually used
  real(dp) :: ainv(max_basis,max_basis), rhs(max_basis)
  logical :: ok
  integer :: o, mo, a, k

  coef = 0.0_dp
  do o = order, 1, -1
   mo = basis_size(ndim, o)
   if (npts < mo) cycle
   call invert(mo, amat, ainv, ok)
   if (.not. ok) cycle
   coef(0,1:mo) = ainv(1:mo,1)
   do a = 1, ndim
    ! A grad_a gamma = grad_a p(0) - (grad_a A) gamma
    rhs(1:mo) = 0.0_dp
    do k = 1, mo
     rhs(1:mo) = rhs(1:mo) - damat(a,1:mo,k)*coef(0,k)
    enddo
    rhs(1+a) = rhs(1+a) + 1.0_dp/hi
    do k = 1, mo
     coef(a,1:mo) = coef(a,1:mo) + ainv(1:mo,k)*rhs(k)
    enddo
   enddo
   used = o
   return
  enddo
  ! Shepard (order 0, eq. 30): gamma = 1/sum W, grad gamma = -grad(sum W)/(sum W)^2.
  coef(0,1) = 1.0_dp/amat(1,1)
  coef(1:3,1) = -damat(:,1,1)/amat(1,1)**2
  used = 0
 end subroutine mls_coefficients

 !> Inverse of a small matrix by Gauss-Jordan with partial pivoting and a condition guard.
 pure subroutine invert(mo, amat, ainv, ok)
  integer, intent(in) :: mo                          !< order of the leading block used
  real(dp), intent(in) :: amat(max_basis,max_basis)
  real(dp), intent(out) :: ainv(max_basis,max_basis) !< inverse of the leading mo x mo block
  logical, intent(out) :: ok
  real(dp) :: work(max_basis,2*max_basis), row(2*max_basis), scale
  integer :: c, r, piv, w

  w = 2*mo
  work(1:mo,1:mo) = amat(1:mo,1:mo)
  work(1:mo,mo+1:w) = 0.0_dp
  do c = 1, mo
   work(c,mo+c) = 1.0_dp
  enddo
  scale = maxval(abs(amat(1:mo,1:mo)))
  ok = .false.
  do c = 1, mo
   piv = c - 1 + maxloc(abs(work(c:mo,c)), dim=1)
   if (.not. (abs(work(piv,c)) > pivot_tol*scale)) return
   if (piv /= c) then
    row(1:w) = work(c,1:w)
    work(c,1:w) = work(piv,1:w)
    work(piv,1:w) = row(1:w)
   endif
   work(c,1:w) = work(c,1:w)/work(c,c)
   do r = 1, mo
    if (r /= c) work(r,1:w) = work(r,1:w) - work(r,c)*work(c,1:w)
   enddo
  enddo
  ainv(1:mo,1:mo) = work(1:mo,mo+1:w)
  ok = maxval(sum(abs(amat(1:mo,1:mo)), dim=1))*maxval(sum(abs(ainv(1:mo,1:mo)), dim=1)) &
       <= cond_max
 end subroutine invert


 !> Separation dx = x_i - x_j, its square r2 and h_ij = (h_i + h_j)/2 of a pair.
 pure subroutine pair_separation(xi, xj, hi, hj, dx, r2, hij)
  real(dp), intent(in) :: xi(3), xj(3), hi, hj
  real(dp), intent(out) :: dx(3), r2, hij
  dx = xi - xj
  r2 = dx(1)*dx(1) + dx(2)*dx(2) + dx(3)*dx(3)
  hij = pair_h(hi, hj)
 end subroutine pair_separation

 !> Partition-of-unity sums sum_j phi_j(x_i) and sum_j grad phi_j(x_i), self included (eq. 24).
 subroutine mls_shape_sums(kc, n, ndim, mb, x, h, nstart, nlist, coef, phisum, gphisum)
  type(pair_kernel_t), intent(in) :: kc       !< the run's kernel
  integer, intent(in) :: n, ndim, mb
  real(dp), intent(in) :: x(3,n), h(n), coef(0:3,mb,n)
  integer(i8), intent(in) :: nstart(n+1)
  integer, intent(in) :: nlist(*)
  real(dp), intent(out) :: phisum(n), gphisum(3,n)
  real(dp) :: dx(3), r2, hij, w, gw(3), p(max_basis), c(0:3)
  integer(i8) :: k
  integer :: i, j

  !$omp parallel do default(none) schedule(dynamic, pair_chunk) if(n >= min_parallel) private(j,k,dx,r2,hij,w,gw,p,c) &
  !$omp shared(coef, gphisum, h, kc, mb, n, ndim, nstart, phisum, x)
  do i = 1, n
   w = self_w(kc, h(i))
   c = coef(:,1,i)                     ! p(0) = e_1
   phisum(i) = w*c(0)
   gphisum(:,i) = w*c(1:3)
   do k = nstart(i), nstart(i+1) - 1
    j = nlist(k)
    call pair_separation(x(:,i), x(:,j), h(i), h(j), dx, r2, hij)
    if (.not. pair_inside(kc, r2, hij)) cycle
    call pair_w_gradient(kc, dx, r2, hij, w, gw)
    call basis(ndim, mb, -dx/h(i), p)
    c = matmul(coef(:,:,i), p(1:mb))
    phisum(i) = phisum(i) + w*c(0)
    gphisum(:,i) = gphisum(:,i) + gw*c(0) + w*c(1:3)
   enddo
  enddo
  !$omp end parallel do
 end subroutine mls_shape_sums

 !> The ghosts' coefficients, in place after the particles' (coef(:,:,n+k), k = 1 .. gl%n): those
 !! of a ghost's source seen through x' = S x + o (S diagonal signs): the basis functions p_k
 !! change sign as their monomials do (sigma_k = 1, S_aa, S_aa S_bb), so A' = D A D with
 !! D = diag(sigma), gamma' = D gamma, and grad_b gamma' = S_bb D grad_b gamma.
 subroutine mls_ghost_coefficients(ndim, mb, n, gl, coef)
  integer, intent(in) :: ndim, mb, n
  type(ghost_list), intent(in) :: gl
  real(dp), intent(inout) :: coef(0:3,mb,n+gl%n)   !< gamma, grad gamma [1, 1/cm]: 1 .. n in
  real(dp) :: sig(max_basis), xi(3)
  integer :: k, b
  do k = 1, gl%n
   ! sigma_k: the basis of the sign vector itself (1, s_a, s_a s_b)
   xi = gl%sgn(:,k)
   call basis(ndim, mb, xi, sig)
   do b = 0, 3
    coef(b,:,n+k) = coef(b,:,gl%src(k))*sig(1:mb)
    if (b > 0) coef(b,:,n+k) = coef(b,:,n+k)*gl%sgn(b,k)
   enddo
  enddo
 end subroutine mls_ghost_coefficients

end module sph_mls
