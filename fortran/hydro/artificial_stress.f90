!> Monaghan's artificial stress against the tensile instability, per particle.
!!
!! References: J. J. Monaghan (2000), "SPH without a tensile instability",
!! J. Comput. Phys. 159, 290; J. P. Gray, J. J. Monaghan & R. P. Swift (2001),
!! "SPH elastic dynamics", Comput. Methods Appl. Mech. Engrg. 190, 6641.
!!
!! The stress sigma_i = -P_i I + S_i (paper eq. 3) over rho_i^2 is rotated to
!! its principal axes, each tensile (positive) principal component T'_a gives
!! R'_a = -epsilon T'_a and each compressive one R'_a = 0, and R' is rotated
!! back: R_i = Q diag(R'_a) Q^T with sigma_i/rho_i^2 = Q diag(T'_a) Q^T.  Only
!! the ndim x ndim block that the forces of an ndim-dimensional run see is
!! used: 1D is trivial (R_xx), 2D an analytic 2 x 2 rotation, 3D cyclic Jacobi
!! rotations.  The pair loops (pass2_*) add m_j (R_i + R_j) f_ij^n . grad_i W_ij
!! to dv_i/dt and the matching -m_j f_ij^n v_ij . R_i . grad_i W_ij to de_i/dt,
!! f_ij = W(r_ij, h_ij)/W(dx_ij, h_ij), so momentum and total energy stay
!! conserved exactly as with eqs. 8 and 10.
!!
!! Units (cm-g-us): sigma [Mbar], rho [g/cm^3], R [Mbar cm^6/g^2 = cm^5/(g us^2)];
!! epsilon [1].  R is a symmetric tensor in Voigt order (xx, yy, zz, xy, yz, xz).
module sph_artificial_stress
 use sph_kinds, only: dp, min_parallel
 use pair_kernel, only: pair_kernel_t, shape_value, shape_values
 use pair_cache, only: force_cache
 use pair_blocks, only: pair_block, block
 use utils_tensor, only: voigt_dot
 implicit none
 private
 public :: artificial_stress, principal_axes, pair_factor, art_pair_terms, art_block_terms

contains

 !> Artificial stress R_i [cm^5/(g us^2)] of n particles from sigma_i/rho_i^2 (Monaghan 2000).
 subroutine artificial_stress(n, ndim, ns, rho, p, s, epsilon, r)
  integer, intent(in) :: n, ndim, ns      !< ns = n with deviatoric stress, else 1 (unused)
  real(dp), intent(in) :: rho(n), p(n)    !< density [g/cm^3], pressure [Mbar]
  real(dp), intent(in) :: s(6,ns)         !< deviatoric stress [Mbar], Voigt
  real(dp), intent(in) :: epsilon         !< strength of the artificial stress [1]
  real(dp), intent(out) :: r(6,n)
  real(dp) :: t(3,3), q(3,3), lam(3), rd(3), rr(3,3)
  integer :: i, a
  logical :: has_stress

  has_stress = ns == n
  !$omp parallel do default(none) schedule(static) if(n >= min_parallel) private(t,q,lam,rd,rr,a) &
  !$omp shared(epsilon, has_stress, n, ndim, p, r, rho, s)
  do i = 1, n
   t = 0.0_dp
   do a = 1, 3
    t(a,a) = -p(i)
   enddo
   if (has_stress) then
    t(1,1) = t(1,1) + s(1,i)
    t(2,2) = t(2,2) + s(2,i)
    t(3,3) = t(3,3) + s(3,i)
    t(1,2) = s(4,i)
    t(2,1) = s(4,i)
    t(2,3) = s(5,i)
    t(3,2) = s(5,i)
    t(1,3) = s(6,i)
    t(3,1) = s(6,i)
   endif
   t = t/(rho(i)*rho(i))
   call principal_axes(ndim, t, lam, q)
   rd = 0.0_dp
   do a = 1, ndim
    if (lam(a) > 0.0_dp) rd(a) = -epsilon*lam(a)
   enddo
   rr = 0.0_dp
   do a = 1, ndim
    rr = rr + rd(a)*spread(q(:,a), 2, 3)*spread(q(:,a), 1, 3)
   enddo
   r(:,i) = [rr(1,1), rr(2,2), rr(3,3), rr(1,2), rr(2,3), rr(1,3)]
  enddo
  !$omp end parallel do
 end subroutine artificial_stress

 !> Eigenvalues lam and eigenvectors (columns of q) of the ndim x ndim block of a symmetric t.
 !! Outside the block q is the identity and lam = 0.
 pure subroutine principal_axes(ndim, t, lam, q)
  integer, intent(in) :: ndim
  real(dp), intent(in) :: t(3,3)
  real(dp), intent(out) :: lam(3), q(3,3)
  real(dp) :: a(3,3), c, sn, theta, tau, off, scale
  integer :: sweep, ip, iq, k

  q = 0.0_dp
  do k = 1, 3
   q(k,k) = 1.0_dp
  enddo
  lam = 0.0_dp
  select case (ndim)
  case (1)
   lam(1) = t(1,1)
  case (2)
   ! Analytic rotation by theta with tan(2 theta) = 2 t_xy/(t_xx - t_yy).
   theta = 0.5_dp*atan2(2.0_dp*t(1,2), t(1,1) - t(2,2))
   c = cos(theta)
   sn = sin(theta)
   q(1,1) = c
   q(2,1) = sn
   q(1,2) = -sn
   q(2,2) = c
   lam(1) = c*c*t(1,1) + 2.0_dp*c*sn*t(1,2) + sn*sn*t(2,2)
   lam(2) = sn*sn*t(1,1) - 2.0_dp*c*sn*t(1,2) + c*c*t(2,2)
  case default
   ! Cyclic Jacobi: rotate away each off-diagonal element in turn until they vanish.
   a = t
   scale = abs(a(1,1)) + abs(a(2,2)) + abs(a(3,3)) + abs(a(1,2)) + abs(a(2,3)) + abs(a(1,3))
   do sweep = 1, 50
    off = abs(a(1,2)) + abs(a(2,3)) + abs(a(1,3))
    if (off <= 1.0e-15_dp*scale .or. off == 0.0_dp) exit
    do ip = 1, 2
     do iq = ip + 1, 3
      if (a(ip,iq) == 0.0_dp) cycle
      theta = (a(iq,iq) - a(ip,ip))/(2.0_dp*a(ip,iq))
      tau = sign(1.0_dp, theta)/(abs(theta) + sqrt(theta*theta + 1.0_dp))
      c = 1.0_dp/sqrt(tau*tau + 1.0_dp)
      sn = tau*c
      call rotate(a, q, ip, iq, c, sn)
     enddo
    enddo
   enddo
   lam = [a(1,1), a(2,2), a(3,3)]
  end select
 end subroutine principal_axes

 !> Jacobi rotation in the (ip,iq) plane: a <- J^T a J, q <- q J.
 pure subroutine rotate(a, q, ip, iq, c, sn)
  real(dp), intent(inout) :: a(3,3), q(3,3)
  integer, intent(in) :: ip, iq
  real(dp), intent(in) :: c, sn
  real(dp) :: colp(3), colq(3)
  colp = a(:,ip)
  colq = a(:,iq)
  a(:,ip) = c*colp - sn*colq
  a(:,iq) = sn*colp + c*colq
  colp = a(ip,:)
  colq = a(iq,:)
  a(ip,:) = c*colp - sn*colq
  a(iq,:) = sn*colp + c*colq
  a(ip,iq) = 0.0_dp
  a(iq,ip) = 0.0_dp
  colp = q(:,ip)
  colq = q(:,iq)
  q(:,ip) = c*colp - sn*colq
  q(:,iq) = sn*colp + c*colq
 end subroutine rotate

 !> f_ij^n = (W(r_ij, h_ij)/W(dx_ij, h_ij))^n of the run's kernel with the pair's mean spacing
 !! dx_ij = (dx_i + dx_j)/2, dx = (m/rho)^(1/d) [cm]; 0 if dx_ij >= R h_ij (W(dx_ij) = 0).
 pure real(dp) function pair_factor(kc, spacing_i, spacing_j, q, hinv, nexp)
  type(pair_kernel_t), intent(in) :: kc          !< the run's kernel
  real(dp), intent(in) :: spacing_i, spacing_j   !< the particles' spacings [cm]
  real(dp), intent(in) :: q                      !< r_ij/h_ij
  real(dp), intent(in) :: hinv                   !< 1/h_ij [1/cm]
  integer, intent(in) :: nexp
  real(dp) :: ratio(1)
  pair_factor = shape_value(kc, 0.5_dp*(spacing_i + spacing_j)*hinv)
  if (pair_factor > 0.0_dp) then
   ratio = shape_value(kc, q)/pair_factor
   call powers_by_squaring(1, ratio, nexp)
   pair_factor = ratio(1)
  endif
 end function pair_factor

 !> x_k**n [1] of m numbers for an integer n >= 0 by repeated squaring: the products, in the
 !! order, of libgcc's __powidf2 (which x**n with a variable n calls), so each is the same
 !! bits, in loops the compiler inlines and vectorises.
 pure subroutine powers_by_squaring(m, x, n)
  integer, intent(in) :: m, n
  real(dp), intent(inout) :: x(m)
  real(dp) :: y(m)
  integer :: bits
  y = merge(x, 1.0_dp, mod(n, 2) == 1)
  bits = n/2
  do while (bits > 0)
   x = x*x
   if (mod(bits, 2) == 1) y = y*x
   bits = bits/2
  enddo
  x = y
 end subroutine powers_by_squaring

 !> The pair's artificial-stress terms: a_i += m_j f_ij^n (R_i + R_j) . grad_i W_ij and
 !! de_i/dt -= m_j f_ij^n v_ij . R_i . grad_i W_ij, given mf = m_j f_ij^n [g].
 pure subroutine art_pair_terms(mf, ri, rj, gw, dv, ai, dei)
  real(dp), intent(in) :: mf, ri(6), rj(6), gw(3), dv(3)
  real(dp), intent(inout) :: ai(3), dei
  real(dp) :: rij(6), tg(3)
  rij = mf*(ri + rj)
  ai = ai + voigt_dot(rij, gw)
  tg = voigt_dot(mf*ri, gw)
  dei = dei - (dv(1)*tg(1) + dv(2)*tg(2) + dv(3)*tg(3))
 end subroutine art_pair_terms

 !> The artificial-stress terms of particle i's packed pairs pb (pair_blocks), in the
 !! pair-volume form with the density ratios rr_k = rho_i/rho_j and ir_k = rho_j/rho_i (1 for
 !! eqs. 8, 10 and the stress-difference method): fij_k = m_j f_ij^n [g] (pair_factor), the
 !! acceleration increments da_k = fij_k (rr_k R_i + ir_k R_j) . grad_i W_ij and the heating
 !! decrements de_k = v_ij . (fij_k rr_k R_i) . grad_i W_ij (art_pair_terms, one pair at a time).
 subroutine art_block_terms(cache, i, pb, rr, ir, nexp, fij, da, de)
  type(force_cache), intent(in) :: cache
  integer, intent(in) :: i
  type(pair_block), intent(in) :: pb
  real(dp), intent(in) :: rr(block), ir(block)   !< rho_i/rho_j, rho_j/rho_i [1]
  integer, intent(in) :: nexp             !< exponent n of f_ij^n
  real(dp), intent(out) :: fij(block), da(block,3), de(block)
  real(dp) :: qa(block), fa(block), fq(block), ri(6), rij(6), rii(6), tg(3)
  integer :: k, m, e

  m = pb%m
  ri = cache%rart(:,i)
  do k = 1, m
   qa(k) = 0.5_dp*(cache%spacing(i) + cache%spacing(pb%j(k)))*pb%hinv(k)
  enddo
  call shape_values(cache%kern, m, qa, .false., fa)
  call shape_values(cache%kern, m, pb%q, .false., fq)
  do k = 1, m
   fq(k) = fq(k)/merge(fa(k), 1.0_dp, fa(k) > 0.0_dp)
  enddo
  call powers_by_squaring(m, fq, nexp)
  do k = 1, m
   fij(k) = pb%mj(k)*merge(fq(k), fa(k), fa(k) > 0.0_dp)
  enddo
  do k = 1, m
   do e = 1, 6
    rij(e) = fij(k)*(rr(k)*ri(e) + cache%rart(e,pb%j(k))*ir(k))
    rii(e) = fij(k)*(rr(k)*ri(e))
   enddo
   da(k,1) = rij(1)*pb%gw(k,1) + rij(4)*pb%gw(k,2) + rij(6)*pb%gw(k,3)
   da(k,2) = rij(4)*pb%gw(k,1) + rij(2)*pb%gw(k,2) + rij(5)*pb%gw(k,3)
   da(k,3) = rij(6)*pb%gw(k,1) + rij(5)*pb%gw(k,2) + rij(3)*pb%gw(k,3)
   tg(1) = rii(1)*pb%gw(k,1) + rii(4)*pb%gw(k,2) + rii(6)*pb%gw(k,3)
   tg(2) = rii(4)*pb%gw(k,1) + rii(2)*pb%gw(k,2) + rii(5)*pb%gw(k,3)
   tg(3) = rii(6)*pb%gw(k,1) + rii(5)*pb%gw(k,2) + rii(3)*pb%gw(k,3)
   de(k) = pb%dv(k,1)*tg(1) + pb%dv(k,2)*tg(2) + pb%dv(k,3)*tg(3)
  enddo
 end subroutine art_block_terms

end module sph_artificial_stress
