!> Conservative smoothing of the velocity, the specific internal energy and
!! the deviatoric stress, once per step after the second kick.
!!
!! References: Wen, Hicks & Swegle (1994), "Stabilizing SPH with conservative
!! smoothing", Sandia report SAND94-1932; Randles & Libersky (1996), "Smoothed
!! particle hydrodynamics: some recent improvements and applications", Comput.
!! Methods Appl. Mech. Engrg. 139, 375 (part of their stress-difference method);
!! the pairwise symmetric weight 2 m_j/(rho_i + rho_j) W_ij is Balsara's (1995).
!!
!! Randles & Libersky relax each field toward its kernel average,
!!   f_i <- f_i + alpha (fbar_i - f_i),  fbar_i = sum_j V_j f_j W_ij / sum_j V_j W_ij,
!! with the self term in both sums.  Here the same average is written with a
!! weight that is symmetric in i and j, so that the update is a pairwise exchange:
!!   m_i df_i = sum_j C_ij (f_j - f_i),
!!   C_ij = alpha m_i m_j (2/(rho_i + rho_j)) W(r_ij, h_ij) / max(D_i, D_j),
!!   D_i = (m_i/rho_i) W(0, h_i) + sum_j (2 m_j/(rho_i + rho_j)) W(r_ij, h_ij),
!! h_ij = (h_i + h_j)/2, over neighbours of the same material only (the fields
!! of different materials are not averaged: a fluid keeps S = 0, and e is not
!! carried across an EOS boundary), nor across a crack (pairs with a fully damaged
!! particle or a broken bond, damage_pairs).  Inside a uniform body D_i = D_j and this is
!! the published form; everywhere sum_j C_ij <= alpha m_i, so with 0 <= alpha <= 1
!! each new f_i is a convex combination of old values (no new extrema, a uniform
!! field is unchanged exactly).  C_ij = C_ji bitwise, so sum_i m_i v_i and
!! sum_i m_i e_i change only by round-off.  S is averaged the same way; the next
!! kick's radial return applies the yield surface to it.
!!
!! Energy, per pair: the velocity exchange changes the kinetic energy by
!!   dK = -sum_pairs C_ij |v_i - v_j|^2 + (1/2) sum_i m_i |dv_i|^2,
!! and each particle is heated by its share of it,
!!   m_i de_i += (1/2) sum_j C_ij |v_i - v_j|^2 - (1/2) m_i |dv_i|^2,
!! which sums to -dK exactly, so the total energy (kinetic + internal) changes
!! only by round-off.  The heating of every particle is non-negative: by
!! Cauchy-Schwarz m_i |dv_i|^2 <= (sum_j C_ij/m_i) sum_j C_ij |v_ij|^2 <=
!! alpha sum_j C_ij |v_ij|^2, so it is at least (1 - alpha)/2 sum_j C_ij |v_ij|^2.
!! A per-particle balance (e_i absorbing -d(v_i^2/2) alone) would cool the
!! particles that the smoothing speeds up and could drive e negative; the pair
!! form cannot: with e >= 0 on entry, e >= 0 after.
!!
!! Runtime parameter: alpha (deck `conservative_smoothing alpha`), 0 = off (the
!! caller then does not call this module at all).  Gather loops only (each
!! particle sums over its own neighbour list, old values in, new values out):
!! results are bitwise independent of the thread count.
!! Units: those of the fields (cm/us, cm^2/us^2, Mbar); C_ij [g].
module sph_smoothing
 use sph_kinds, only: dp, i8, min_parallel, pair_chunk
 use kernel_cubic, only: kernel_norm, shape_f, h_power
 use bnd_ghosts, only: ghost_list, ghost_columns, ghost_voigt_columns, ghost_int_columns
 use damage_pairs, only: pair_rule, pair_cut
 implicit none
 private
 public :: conservative_smoothing
 ! Rows of the passes' neighbour data: position, h, mass, density, velocity, energy, 1/D.
 integer, parameter :: k_x = 1, k_h = 4, k_m = 5, k_rho = 6, k_v = 7, k_e = 10, k_dinv = 11

contains

 !> Smooth v [cm/us], e [cm^2/us^2] and (ns = n) S [Mbar] toward their kernel averages (see header).
 subroutine conservative_smoothing(n, ndim, ns, alpha, x, m, rho, h, mat, nstart, nlist, gl, v, &
                                   e, s, rule)
  integer, intent(in) :: n, ndim, ns   !< ns = n with deviatoric stress, else 1 (unused)
  real(dp), intent(in) :: alpha        !< smoothing coefficient [1], 0 < alpha <= 1
  real(dp), intent(in) :: x(3,n), m(n), rho(n), h(n)
  integer, intent(in) :: mat(n)
  integer(i8), intent(in) :: nstart(n+1)
  integer, intent(in) :: nlist(*)
  type(ghost_list), intent(in) :: gl   !< ghosts: neighbours n+1 .. n+gl%n
  real(dp), intent(inout) :: v(3,n), e(n), s(6,ns)
  type(pair_rule), intent(in) :: rule  !< pairs not smoothed: across a crack
  real(dp), allocatable :: dinv(:), g(:), hot(:,:), vn(:,:), en(:), sn(:,:), se(:,:)
  integer, allocatable :: mate(:)
  real(dp) :: sigma, cij, dvi(3), dei, heat, dsi(6), vij(3), dx(3), hinv, hs, rs, t, di
  logical :: stress
  integer(i8) :: k
  integer :: i, j

  sigma = kernel_norm(ndim)
  stress = ns == n
  ! What the pair loops read of a neighbour, packed contiguously: x, h, m, rho, then
  ! (second pass) v, e, 1/D.  g: 2 W(r_ij, h_ij)/(rho_i + rho_j) of every listed pair
  ! (0 across materials), kept for the second pass.
  allocate(dinv(n), g(nstart(n+1) - 1), hot(k_dinv,n+gl%n), vn(3,n), en(n), sn(6,ns))
  allocate(mate(n+gl%n), se(6,merge(n+gl%n, 1, stress)))
  mate(1:n) = mat
  call ghost_int_columns(gl, n, mate)
  if (stress) then
   se(:,1:n) = s
   call ghost_voigt_columns(gl, n, se)
  endif
  !$omp parallel do default(none) schedule(static) if(n >= min_parallel) &
  !$omp shared(e, h, hot, m, n, rho, v, x)
  do i = 1, n
   hot(k_x:k_x+2,i) = x(:,i)
   hot(k_h,i) = h(i)
   hot(k_m,i) = m(i)
   hot(k_rho,i) = rho(i)
   hot(k_v:k_v+2,i) = v(:,i)
   hot(k_e,i) = e(i)
  enddo
  !$omp end parallel do
  call ghost_columns(gl, n, hot, [k_x], [k_v])
  !$omp parallel do default(none) schedule(dynamic, pair_chunk) private(j,k,dx,hinv,hs,rs,t,di) if(n >= min_parallel) &
  !$omp shared(dinv, g, h, hot, m, mat, n, ndim, nstart, rho, sigma, x) &
  !$omp shared(mate, rule)
  do i = 1, n
   di = m(i)/rho(i)*sigma*h_power(1.0_dp/h(i), ndim)*shape_f(0.0_dp)
   do k = nstart(i), nstart(i+1) - 1
    j = nlist(k)
    g(k) = 0.0_dp
    if (mate(j) /= mat(i)) cycle
    if (rule%active) then
     if (pair_cut(rule, i, j, -1.0_dp)) cycle        ! (as if in tension: cut by any separation)
    endif
    ! from operands that are the same bits for (j,i), with one division:
    ! t = 1/((h_i + h_j)(rho_i + rho_j)), 1/h_ij = 2 (rho_i + rho_j) t
    dx = x(:,i) - hot(k_x:k_x+2,j)
    hs = h(i) + hot(k_h,j)
    rs = rho(i) + hot(k_rho,j)
    t = 1.0_dp/(hs*rs)
    hinv = 2.0_dp*rs*t
    g(k) = (2.0_dp*hs*t)*sigma*h_power(hinv, ndim)* &
           shape_f(sqrt(dx(1)*dx(1) + dx(2)*dx(2) + dx(3)*dx(3))*hinv)
    di = di + hot(k_m,j)*g(k)
   enddo
   dinv(i) = 1.0_dp/di
   hot(k_dinv,i) = dinv(i)
  enddo
  !$omp end parallel do
  call ghost_columns(gl, n, hot, [k_x], [k_v])      ! the ghosts' 1/D are their sources'
  !$omp parallel do default(none) schedule(dynamic, pair_chunk) private(j,k,cij,dvi,dei,heat,dsi,vij) if(n >= min_parallel) &
  !$omp shared(alpha, dinv, e, en, g, hot, m, n, nstart, s, sn, stress, v, vn) &
  !$omp shared(se)
  do i = 1, n
   dvi = 0.0_dp
   dei = 0.0_dp
   heat = 0.0_dp
   dsi = 0.0_dp
   do k = nstart(i), nstart(i+1) - 1
    if (g(k) <= 0.0_dp) cycle
    j = nlist(k)
    ! C_ij of the header, the same bits as C_ji; min(1/D_i, 1/D_j) = 1/max(D_i, D_j)
    cij = alpha*((m(i)*hot(k_m,j))*g(k))*min(dinv(i), hot(k_dinv,j))
    vij = hot(k_v:k_v+2,j) - v(:,i)
    dvi = dvi + cij*vij
    dei = dei + cij*(hot(k_e,j) - e(i))
    heat = heat + cij*(vij(1)*vij(1) + vij(2)*vij(2) + vij(3)*vij(3))
    if (stress) dsi = dsi + cij*(se(:,j) - s(:,i))
   enddo
   dvi = dvi/m(i)
   vn(:,i) = v(:,i) + dvi
   en(i) = e(i) + (dei + 0.5_dp*heat)/m(i) - 0.5_dp*(dvi(1)*dvi(1) + dvi(2)*dvi(2) + dvi(3)*dvi(3))
   if (stress) sn(:,i) = s(:,i) + dsi/m(i)
  enddo
  !$omp end parallel do
  !$omp parallel do default(none) schedule(static) if(n >= min_parallel) &
  !$omp shared(e, en, n, s, sn, stress, v, vn)
  do i = 1, n
   v(:,i) = vn(:,i)
   e(i) = en(i)
   if (stress) s(:,i) = sn(:,i)
  enddo
  !$omp end parallel do
 end subroutine conservative_smoothing

end module sph_smoothing
