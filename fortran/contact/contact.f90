!> Contact between bodies (sphinxpy/physics/contact.py, docs/contact.md): which pairs of
!! particles leave the SPH sums, the penalty force between them and its time-step vote.
!!
!! A pair of particles of different bodies whose body pair has a penalty model (stiffness
!! factor k > 0 in ctl%contact_table) is cut out of every SPH sum (through damage_pairs'
!! pair_cut, which every pair pass calls), so no stress crosses the interface.  Instead, when
!! r_ij < s_ij = (s_i + s_j)/2 the Hertz-like penalty of LAMMPS SMD (Ganzenmueller 2015)
!!   F_ij = k K_ij s_ij^(d-1) q^(3/2) n_ij,  q = (s_ij - r_ij)/s_ij,  K_ij = (K_i + K_j)/2,
!! pushes i away from j (n_ij = (x_i - x_j)/r_ij), the gradient of the pair potential
!!   U_ij = k K_ij s_ij^d q^(5/2) / (5/2).
!! The pair terms use the same bits on both sides (symmetric in i and j), so momentum is
!! conserved to round-off; each particle gathers over its own neighbours.
module contact
 use sph_kinds, only: dp, i8, min_parallel, pair_chunk
 use sph_codes, only: vote_contact
 use sph_state, only: particle_state, run_controls
 use bnd_ghosts, only: ghost_list
 use pair_cache, only: c_x, c_m
 implicit none
 private
 public :: contact_setup, contact_pair, contact_forces, contact_vote

 integer, parameter :: table_bodies = 16   !< sphinxpy/physics/contact.py TABLE_BODIES

 !> Per column (particles 1 .. n and ghosts n+1 .. n+ng): body, contact size, modulus.
 type, public :: contact_rule
  logical :: active = .false.
  real(dp) :: factor(0:table_bodies-1, 0:table_bodies-1) = 0.0_dp  !< stiffness factor k
  integer, allocatable :: body(:)       !< body index (0-based)
  real(dp), allocatable :: size(:)      !< contact size s [cm]
  real(dp), allocatable :: modulus(:)   !< bulk modulus K [Mbar]
 end type contact_rule

contains

 !> The contact rule of a derivative evaluation (inactive without the contact package).
 subroutine contact_setup(ps, ctl, gl, rule)
  type(particle_state), intent(in) :: ps
  type(run_controls), intent(in) :: ctl
  type(ghost_list), intent(in) :: gl
  type(contact_rule), intent(out) :: rule
  integer :: nt
  if (.not. ctl%has_contact) return
  rule%active = .true.
  rule%factor = reshape(ctl%contact_table, [table_bodies, table_bodies])
  nt = ps%n + gl%n
  allocate(rule%body(nt), rule%size(nt), rule%modulus(nt))
  rule%body(1:ps%n) = ps%body
  rule%size(1:ps%n) = ps%contact_size
  rule%modulus(1:ps%n) = ps%contact_modulus
  if (gl%n == 0) return
  rule%body(ps%n+1:nt) = ps%body(gl%src)
  rule%size(ps%n+1:nt) = ps%contact_size(gl%src)
  rule%modulus(ps%n+1:nt) = ps%contact_modulus(gl%src)
 end subroutine contact_setup

 !> Stiffness factor k of the pair of columns (i, j): 0 when the ordinary sums join them.
 pure real(dp) function contact_pair(rule, i, j)
  type(contact_rule), intent(in) :: rule
  integer, intent(in) :: i, j
  contact_pair = 0.0_dp
  if (rule%body(i) == rule%body(j)) return
  contact_pair = rule%factor(min(rule%body(i), table_bodies - 1), &
                             min(rule%body(j), table_bodies - 1))
 end function contact_pair

 !> Adds the penalty accelerations [cm/us^2] of n particles to a; their share of the penalty
 !! energy [g cm^2/us^2] and contact frequency [1/us] (for contact_vote).
 subroutine contact_forces(n, ndim, rule, hot, nstart, nlist, a, energy, rate)
  integer, intent(in) :: n, ndim
  type(contact_rule), intent(in) :: rule
  real(dp), intent(in) :: hot(:,:)        !< the force cache's rows of particles and ghosts
  integer(i8), intent(in) :: nstart(n+1)
  integer, intent(in) :: nlist(*)
  real(dp), intent(inout) :: a(3,n)
  real(dp), intent(out) :: energy(n), rate(n)
  real(dp) :: fi(3), dx(3), r2, r, s, q, kij, fmag, ui, stiff, f
  integer(i8) :: k
  integer :: i, j

  !$omp parallel do default(none) schedule(dynamic, pair_chunk) if(n >= min_parallel) &
  !$omp shared(n, ndim, rule, hot, nstart, nlist, a, energy, rate) &
  !$omp private(j, k, fi, dx, r2, r, s, q, kij, fmag, ui, stiff, f)
  do i = 1, n
   fi = 0.0_dp
   ui = 0.0_dp
   stiff = 0.0_dp
   do k = nstart(i), nstart(i+1) - 1
    j = nlist(k)
    f = contact_pair(rule, i, j)
    if (f <= 0.0_dp) cycle
    s = 0.5_dp*(rule%size(i) + rule%size(j))
    dx = hot(c_x:c_x+2,i) - hot(c_x:c_x+2,j)
    r2 = dx(1)*dx(1) + dx(2)*dx(2) + dx(3)*dx(3)
    if (r2 >= s*s .or. r2 <= 0.0_dp) cycle
    r = sqrt(r2)
    q = (s - r)/s
    kij = f*0.5_dp*(rule%modulus(i) + rule%modulus(j))*s**(ndim - 1)
    fmag = kij*q*sqrt(q)
    fi = fi + (fmag/r)*dx
    ui = ui + 0.2_dp*kij*s*q*q*sqrt(q)
    stiff = stiff + 1.5_dp*kij*sqrt(q)/s
   enddo
   a(:,i) = a(:,i) + fi/hot(c_m,i)
   energy(i) = ui
   rate(i) = sqrt(stiff/hot(c_m,i))
  enddo
  !$omp end parallel do
 end subroutine contact_forces

 !> The contact vote: dt <= cfl / max_i rate_i [us]; replaces dt and the limiter when smaller.
 subroutine contact_vote(ps, ctl, dt, limiter)
  type(particle_state), intent(in) :: ps
  type(run_controls), intent(in) :: ctl
  real(dp), intent(inout) :: dt
  integer, intent(inout) :: limiter
  real(dp) :: top
  top = maxval(ps%contact_rate(1:ps%n))
  if (top <= 0.0_dp) return
  if (ctl%cfl/top < dt) then
   dt = ctl%cfl/top
   limiter = vote_contact
  endif
 end subroutine contact_vote

end module contact
