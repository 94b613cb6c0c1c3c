!> The hand-written f2py-visible probes of the sphinxpy Fortran core (f2py reads this file
!! and the generated stepping routines of generated/api_step.f90, nothing else).
!! Free-standing routines with explicit-shape arguments of C kinds that only delegate to
!! the internal modules.  Thread safety: no DATA, SAVE, COMMON or module state.  Python holds
!! (n,3) and (n,6) C-order arrays and passes their transposes, which are
!! Fortran-contiguous (3,n) and (6,n) views: no copies (P4).  Every routine that
!! loops over particles releases the GIL (P5).  Units: cm-g-us throughout.

!> Cubic B-spline kernel W(r,h) and dW/dr for testing and post-processing.
subroutine kernel_values(n, ndim, r, h, w, dwdr)
 use kernel_cubic, only: kernel_w, kernel_dwdr
 implicit none
 integer, intent(in) :: n, ndim
 double precision, intent(in) :: r(n), h(n)
 double precision, intent(out) :: w(n), dwdr(n)
 !f2py integer, intent(hide), depend(r) :: n = len(r)
 w = kernel_w(r, h, ndim)
 dwdr = kernel_dwdr(r, h, ndim)
end subroutine kernel_values

!> h times the integral of |grad W| over the support (kernel_cubic's gradient_norm), for testing.
subroutine kernel_gradient_norm(ndim, kappa)
 use kernel_cubic, only: gradient_norm
 implicit none
 integer, intent(in) :: ndim
 double precision, intent(out) :: kappa
 kappa = gradient_norm(ndim)
end subroutine kernel_gradient_norm

!> Neighbour counts of every particle (support |x_i - x_j| < h_i + h_j), exact list.
subroutine neighbour_counts(n, ndim, x, h, counts)
 use sph_kinds, only: i8
 use neigh_cells, only: build_neighbours
 implicit none
 integer, intent(in) :: n, ndim
 double precision, intent(in) :: x(3,n), h(n)
 integer, intent(out) :: counts(n)
 !f2py threadsafe
 !f2py integer, intent(hide), depend(h) :: n = len(h)
 integer(i8), allocatable :: nstart(:)
 integer, allocatable :: nlist(:)
 allocate(nstart(n+1))
 call build_neighbours(n, ndim, x, h, 1d0, nstart, nlist, counts)
end subroutine neighbour_counts

!> The compressed neighbour list (0-based offsets nstart(n+1), 1-based indices nlist(nnz)).
subroutine neighbour_list(n, nnz, ndim, x, h, nstart, nlist)
 use sph_kinds, only: i8
 use neigh_cells, only: build_neighbours
 implicit none
 integer, intent(in) :: n, nnz, ndim
 double precision, intent(in) :: x(3,n), h(n)
 integer(kind=8), intent(out) :: nstart(n+1)
 integer, intent(out) :: nlist(nnz)
 !f2py threadsafe
 !f2py integer, intent(hide), depend(h) :: n = len(h)
 integer, allocatable :: work(:), counts(:)
 allocate(counts(n))
 call build_neighbours(n, ndim, x, h, 1d0, nstart, work, counts)
 if (nstart(n+1) - 1 /= nnz) then
  nstart = -1
  return
 endif
 nlist = work(1:nnz)
 nstart = nstart - 1
end subroutine neighbour_list

!> Pressure [Mbar] and sound speed [cm/us] from the material table.
subroutine eos_evaluate(n, nmat, npar, mat, eos_id, matpar, rho, e, p, cs)
 use eos, only: eos_update
 implicit none
 integer, intent(in) :: n, nmat, npar
 integer, intent(in) :: mat(n), eos_id(nmat)
 double precision, intent(in) :: matpar(npar, nmat), rho(n), e(n)
 double precision, intent(out) :: p(n), cs(n)
 !f2py threadsafe
 !f2py integer, intent(hide), depend(rho) :: n = len(rho)
 !f2py integer, intent(hide), depend(eos_id) :: nmat = len(eos_id)
 !f2py integer, intent(hide), depend(matpar) :: npar = shape(matpar,0)
 call eos_update(n, nmat, npar, mat, eos_id, matpar, rho, e, p, cs)
end subroutine eos_evaluate

!> Shear modulus mu and yield stress Y [Mbar] of given particle states (eqs. 12, 15).
subroutine strength_point(n, nmat, nspar, mat, str_id, strpar, rho, p, e, eps_p, rate, mu, y)
 use strength, only: shear_modulus, yield_stress
 implicit none
 integer, intent(in) :: n, nmat, nspar
 integer, intent(in) :: mat(n), str_id(nmat)
 double precision, intent(in) :: strpar(nspar, nmat)
 double precision, intent(in) :: rho(n), p(n), e(n)   ! g/cm^3, Mbar, cm^2/us^2
 double precision, intent(in) :: eps_p(n), rate(n)    ! plastic strain, its rate [1/us]
 double precision, intent(out) :: mu(n), y(n)
 !f2py integer, intent(hide), depend(rho) :: n = len(rho)
 !f2py integer, intent(hide), depend(str_id) :: nmat = len(str_id)
 !f2py integer, intent(hide), depend(strpar) :: nspar = shape(strpar,0)
 integer :: i, k
 do i = 1, n
  k = mat(i) + 1
  mu(i) = shear_modulus(str_id(k), strpar(:,k), rho(i), p(i), e(i))
  y(i) = yield_stress(str_id(k), strpar(:,k), rho(i), p(i), e(i), eps_p(i), rate(i))
 enddo
end subroutine strength_point

!> Bodner-Partom state of given deviators: hardness Z [Mbar], D_2^p [1/us^2] (0 if rate-independent).
subroutine viscoplastic_point(n, nmat, nspar, mat, str_id, strpar, s, w_p, z, d2p)
 use strength, only: viscoplastic_state
 implicit none
 integer, intent(in) :: n, nmat, nspar
 integer, intent(in) :: mat(n), str_id(nmat)
 double precision, intent(in) :: strpar(nspar, nmat)
 double precision, intent(in) :: s(6,n)     ! deviatoric stress [Mbar], Voigt
 double precision, intent(in) :: w_p(n)     ! plastic work per unit volume [Mbar]
 double precision, intent(out) :: z(n), d2p(n)
 !f2py integer, intent(hide), depend(w_p) :: n = len(w_p)
 !f2py integer, intent(hide), depend(str_id) :: nmat = len(str_id)
 !f2py integer, intent(hide), depend(strpar) :: nspar = shape(strpar,0)
 integer :: i, k
 do i = 1, n
  k = mat(i) + 1
  call viscoplastic_state(str_id(k), strpar(:,k), s(:,i), w_p(i), z(i), d2p(i))
 enddo
end subroutine viscoplastic_point

!> Velocity gradient dv^a/dx^b [1/us], standard or renormalised, with B_i (Randles & Libersky 1996).
!! Volumes V_j = m_j/rho_j; kernel kern (module kernels' codes, default the cubic), support
!! R h_ij.  For testing the gradient operator of pass 1 on given fields (any vector field may
!! stand for v).
subroutine velocity_gradient(n, ndim, renormalise, x, v, h, m, rho, gradv, bmat, kern)
 use sph_kinds, only: i8
 use neigh_cells, only: build_neighbours
 use sph_kinematics, only: kinematics
 use bnd_ghosts, only: ghost_list
 use pair_kernel, only: pair_kernel_t, kernel_choice
 use damage_pairs, only: pair_rule
 implicit none
 integer, intent(in) :: n, ndim, renormalise, kern
 !f2py integer optional, intent(in) :: kern = 0
 double precision, intent(in) :: x(3,n), v(3,n), h(n), m(n), rho(n)
 double precision, intent(out) :: gradv(3,3,n), bmat(3,3,n)
 !f2py threadsafe
 !f2py integer, intent(hide), depend(h) :: n = len(h)
 integer(i8), allocatable :: nstart(:)
 integer, allocatable :: nlist(:), counts(:)
 double precision, allocatable :: rhow(:), drhodt(:), divv(:), curlv(:), bone(:,:,:)
 integer :: i
 type(ghost_list) :: no_ghosts
 type(pair_rule) :: no_cuts
 type(pair_kernel_t) :: kc
 kc = kernel_choice(kern, ndim)
 allocate(nstart(n+1), counts(n), drhodt(n), divv(n), curlv(n))
 call build_neighbours(n, ndim, x, h, 0.5d0*kc%support, nstart, nlist, counts)
 rhow = rho
 if (renormalise /= 0) then
  call kinematics(kc, n, ndim, n, n, x, v, h, m, nstart, nlist, no_ghosts, .false., rhow, drhodt, divv, &
                  curlv, counts, gradv, bmat, no_cuts)
 else
  allocate(bone(3,3,1))
  call kinematics(kc, n, ndim, n, 1, x, v, h, m, nstart, nlist, no_ghosts, .false., rhow, drhodt, divv, &
                  curlv, counts, gradv, bone, no_cuts)
  bmat = 0d0
  do i = 1, 3
   bmat(i,i,:) = 1d0
  enddo
 endif
end subroutine velocity_gradient

!> Summation density rho_i = sum_j m_j W_ij [g/cm^3] (paper eq. 7, self term included) of given
!! particles with kernel kern (module kernels' codes) and an exact neighbour list; what pass 1
!! forms, for the set-up of consistent masses and for testing.
subroutine summation_density(n, ndim, kern, x, h, m, rho)
 use sph_kinds, only: i8
 use neigh_cells, only: build_neighbours
 use sph_kinematics, only: kinematics
 use bnd_ghosts, only: ghost_list
 use pair_kernel, only: pair_kernel_t, kernel_choice
 use damage_pairs, only: pair_rule
 implicit none
 integer, intent(in) :: n, ndim, kern
 double precision, intent(in) :: x(3,n), h(n), m(n)   ! cm, cm, g
 double precision, intent(out) :: rho(n)
 !f2py threadsafe
 !f2py integer, intent(hide), depend(h) :: n = len(h)
 integer(i8), allocatable :: nstart(:)
 integer, allocatable :: nlist(:), counts(:)
 double precision, allocatable :: v(:,:), drhodt(:), divv(:), curlv(:), gradv(:,:,:), bmat(:,:,:)
 type(ghost_list) :: no_ghosts
 type(pair_rule) :: no_cuts
 type(pair_kernel_t) :: kc
 kc = kernel_choice(kern, ndim)
 allocate(nstart(n+1), counts(n), v(3,n), drhodt(n), divv(n), curlv(n), gradv(3,3,1), bmat(3,3,1))
 v = 0d0
 call build_neighbours(n, ndim, x, h, 0.5d0*kc%support, nstart, nlist, counts)
 call kinematics(kc, n, ndim, 1, 1, x, v, h, m, nstart, nlist, no_ghosts, .true., rho, drhodt, &
                 divv, curlv, counts, gradv, bmat, no_cuts)
end subroutine summation_density

!> MLS velocity gradient dv^a/dx^b [1/us], partition-of-unity sums and basis order used (eqs. 24-29).
!! Kernel kern (default the cubic), support R h_ij.  For testing the MLS shape functions of
!! pass 1 on given fields (any vector field may stand for v).
subroutine mls_gradient(n, ndim, order, x, v, h, gradv, phisum, gphisum, used, kern)
 use sph_kinds, only: i8
 use neigh_cells, only: build_neighbours
 use sph_mls, only: mls_shape_sums, basis_size
 use sph_mls_kinematics, only: mls_kinematics
 use bnd_ghosts, only: ghost_list
 use pair_kernel, only: pair_kernel_t, kernel_choice
 use damage_pairs, only: pair_rule
 implicit none
 integer, intent(in) :: n, ndim, order, kern
 !f2py integer optional, intent(in) :: kern = 0
 double precision, intent(in) :: x(3,n), v(3,n), h(n)
 double precision, intent(out) :: gradv(3,3,n), phisum(n), gphisum(3,n)
 integer, intent(out) :: used(n)
 !f2py threadsafe
 !f2py integer, intent(hide), depend(h) :: n = len(h)
 integer(i8), allocatable :: nstart(:)
 integer, allocatable :: nlist(:), counts(:), flag(:)
 double precision, allocatable :: rho(:), mass(:), drhodt(:), divv(:), curlv(:), coef(:,:,:)
 integer :: mb
 type(pair_rule) :: no_cuts
 type(ghost_list) :: no_ghosts
 type(pair_kernel_t) :: kc
 kc = kernel_choice(kern, ndim)
 mb = basis_size(ndim, order)
 allocate(nstart(n+1), counts(n), rho(n), mass(n), drhodt(n), divv(n), curlv(n), coef(0:3,mb,n))
 call build_neighbours(n, ndim, x, h, 0.5d0*kc%support, nstart, nlist, counts)
 rho = 1d0
 mass = 1d0
 allocate(flag(n))
 flag = 1
 call mls_kinematics(kc, n, ndim, order, mb, n, x, v, h, mass, nstart, nlist, no_ghosts, flag, .false., .true., rho, drhodt, &
                     divv, curlv, counts, gradv, coef, used, no_cuts, .true.)
 call mls_shape_sums(kc, n, ndim, mb, x, h, nstart, nlist, coef, phisum, gphisum)
end subroutine mls_gradient

!> Artificial stress R [cm^5/(g us^2)] of given stresses and densities (Monaghan 2000), for testing.
subroutine artificial_stress_point(n, ndim, rho, p, s, epsilon, r)
 use sph_artificial_stress, only: artificial_stress
 implicit none
 integer, intent(in) :: n, ndim
 double precision, intent(in) :: rho(n), p(n)   ! g/cm^3, Mbar
 double precision, intent(in) :: s(6,n)         ! deviatoric stress [Mbar], Voigt
 double precision, intent(in) :: epsilon
 double precision, intent(out) :: r(6,n)
 !f2py integer, intent(hide), depend(rho) :: n = len(rho)
 call artificial_stress(n, ndim, n, rho, p, s, epsilon, r)
end subroutine artificial_stress_point

!> Conservative smoothing of v, e and (ns = n) S of a given state, as after a step's second kick.
!! Kernel kern (default the cubic), exact neighbour list; for testing (sph_smoothing).
subroutine conservative_smoothing_point(n, ns, ndim, alpha, x, m, rho, h, mat, v, e, s, kern)
 use sph_kinds, only: i8
 use neigh_cells, only: build_neighbours
 use sph_smoothing, only: conservative_smoothing
 use bnd_ghosts, only: ghost_list
 use pair_kernel, only: pair_kernel_t, kernel_choice
 use damage_pairs, only: pair_rule
 implicit none
 integer, intent(in) :: n, ns, ndim, kern
 !f2py integer optional, intent(in) :: kern = 0
 double precision, intent(in) :: alpha
 double precision, intent(in) :: x(3,n), m(n), rho(n), h(n)   ! cm, g, g/cm^3, cm
 integer, intent(in) :: mat(n)
 double precision, intent(inout) :: v(3,n), e(n), s(6,ns)    ! cm/us, cm^2/us^2, Mbar
 !f2py threadsafe
 !f2py integer, intent(hide), depend(h) :: n = len(h)
 !f2py integer, intent(hide), depend(s) :: ns = shape(s,1)
 integer(i8), allocatable :: nstart(:)
 integer, allocatable :: nlist(:), counts(:)
 type(pair_rule) :: no_cuts
 type(ghost_list) :: no_ghosts
 type(pair_kernel_t) :: kc
 kc = kernel_choice(kern, ndim)
 allocate(nstart(n+1), counts(n))
 call build_neighbours(n, ndim, x, h, 0.5d0*kc%support, nstart, nlist, counts)
 call conservative_smoothing(kc, n, ns, alpha, x, m, rho, h, mat, nstart, nlist, no_ghosts, v, e, s, &
                             no_cuts)
end subroutine conservative_smoothing_point

!> OpenMP threads the core will use (1 when built without OpenMP).
subroutine get_threads(nthreads)
 !$ use omp_lib, only: omp_get_max_threads
 implicit none
 integer, intent(out) :: nthreads
 nthreads = 1
 !$ nthreads = omp_get_max_threads()
end subroutine get_threads

!> Set the number of OpenMP threads for the following calls (nthreads >= 1; Python checks).
subroutine set_threads(nthreads)
 !$ use omp_lib, only: omp_set_num_threads
 implicit none
 integer, intent(in) :: nthreads
 !$ call omp_set_num_threads(max(nthreads, 1))
end subroutine set_threads

!> Compiler version and options the core was built with.
subroutine build_info(text)
 use, intrinsic :: iso_fortran_env, only: compiler_version, compiler_options
 implicit none
 character(len=2048), intent(out) :: text
 text = compiler_version()//' | '//compiler_options()
end subroutine build_info
