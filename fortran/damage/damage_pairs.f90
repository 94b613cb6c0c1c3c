!> The pair rule of damage and bonds: whether a pair of neighbours is cut out of the sums.
!!
!! Separation of fully damaged particles (the damage section's `separation`; Wingate et al.
!! 1997, "The Fracture Model"):
!!  - pressure-sum (the paper): a pair with a fully damaged particle is cut while the pair's
!!    pressure sum p_i + p_j is negative: damaged material resists compression, not tension;
!!  - exclude (Benz & Asphaug 1995): a pair with a fully damaged particle is always cut;
!!  - h-reduction (Randles et al. 1995): no cut; the sums use h (1 - 0.2 D) (at least 0.8 h);
!!  - none.
!! Bonds (the paper's "New Directions in Fracture Work"): a pair whose bond is broken is cut,
!! whatever its pressures.  Bonds are ascending entries 2 key + broken of each particle
!! (sphinxpy/physics/damage_setup.py), key = 8 id + image, image the reflections through which
!! a ghost partner is seen (bit a - 1: reflected along axis a).  The rule is symmetric in i
!! and j and uses the same bits on both sides, so the pair sums stay antisymmetric.
!! The pass without pressures (pass 1) calls it with psum = +huge: only exclusion and bonds cut.
!! Pairs of particles of bodies in contact (fortran/contact/contact.f90) are cut always.
module damage_pairs
 use sph_kinds, only: dp, i8
 use sph_codes, only: damage_separation_none, damage_separation_pressure_sum, &
                      damage_separation_exclude, damage_separation_h_reduction, &
                      code_damage_bonds, bond_stress
 use sph_state, only: particle_state, run_controls, material_table
 use bnd_ghosts, only: ghost_list
 use contact, only: contact_rule, contact_setup, contact_pair
 implicit none
 private
 public :: pair_rule_setup, pair_cut, separated, bond_entry, h_reduction_factor

 !> What the pair rule reads: the separation mode and, per column (particles and ghosts), the
 !! damage, the bond key and the bond strength; the particles' bond lists.
 type, public :: pair_rule
  logical :: active = .false.          !< some pair may be cut (damage, bonds or contact)
  logical :: damage = .false.          !< damage or bonds may cut a pair
  logical :: bonds = .false.           !< bond lists are present
  integer :: separation = damage_separation_none
  real(dp), allocatable :: dmg(:)      !< damage D of columns 1 .. n + ng
  integer(i8), allocatable :: key(:)   !< bond key 8 id + image of columns 1 .. n + ng
  real(dp), allocatable :: sbond(:)    !< bond strength [Mbar] of columns (huge: unbreakable)
  integer(i8), pointer, contiguous :: bstart(:) => null()  !< offsets of the bond lists (n + 1)
  integer(i8), pointer, contiguous :: bond(:) => null()    !< bond entries
  type(contact_rule) :: contact        !< pairs of bodies in contact
 end type pair_rule

contains

 !> The pair rule of a derivative evaluation (inactive without damage) and the smoothing
 !! lengths of the pair sums heff [cm] (h-reduction: (n), h (1 - 0.2 D); else size 1, unused).
 subroutine pair_rule_setup(ps, ctl, mt, gl, rule, heff)
  type(particle_state), intent(in) :: ps
  type(run_controls), intent(in) :: ctl
  type(material_table), intent(in) :: mt
  type(ghost_list), intent(in) :: gl
  type(pair_rule), intent(out) :: rule
  real(dp), allocatable, intent(out) :: heff(:)
  integer :: i, k, a, image, nt
  logical :: with_sep

  allocate(heff(1))
  call contact_setup(ps, ctl, gl, rule%contact)
  rule%active = rule%contact%active
  if (.not. ctl%has_damage) return
  with_sep = ctl%damage_separation == damage_separation_pressure_sum .or. &
             ctl%damage_separation == damage_separation_exclude
  rule%bonds = any(mt%damage_id == code_damage_bonds) .and. size(ps%bonds) > 0
  rule%damage = (with_sep .and. any(ps%dcbrt >= 1.0_dp)) .or. rule%bonds
  rule%active = rule%damage .or. rule%contact%active
  rule%separation = ctl%damage_separation
  if (ctl%damage_separation == damage_separation_h_reduction) then
   deallocate(heff)
   allocate(heff(ps%n))
   heff = ps%h*h_reduction_factor(ps%dcbrt**3)
  endif
  if (.not. rule%damage) return
  nt = ps%n + gl%n
  allocate(rule%dmg(nt), rule%key(nt), rule%sbond(nt))
  rule%dmg(1:ps%n) = ps%dcbrt**3
  rule%key(1:ps%n) = 8_i8*ps%id
  do i = 1, ps%n
   k = ps%mat(i) + 1
   rule%sbond(i) = huge(1.0_dp)
   if (mt%damage_id(k) == code_damage_bonds) rule%sbond(i) = mt%damage_par(bond_stress,k)
  enddo
  do i = 1, gl%n
   image = 0
   do a = 1, 3
    if (gl%sgn(a,i) < 0.0_dp) image = image + 2**(a - 1)
   enddo
   rule%dmg(ps%n+i) = rule%dmg(gl%src(i))
   rule%key(ps%n+i) = 8_i8*ps%id(gl%src(i)) + image
   rule%sbond(ps%n+i) = rule%sbond(gl%src(i))
  enddo
  rule%bstart => ps%bonds_start
  rule%bond => ps%bonds
 end subroutine pair_rule_setup

 !> Factor of the smoothing length of a damaged particle, 1 - 0.2 D (Randles et al. 1995:
 !! never below 0.8 of its value).
 elemental real(dp) function h_reduction_factor(d)
  real(dp), intent(in) :: d
  h_reduction_factor = 1.0_dp - 0.2_dp*min(max(d, 0.0_dp), 1.0_dp)
 end function h_reduction_factor

 !> Whether the pair (i, j) leaves the sums: its bodies are in contact, its bond is broken, or
 !! the separation rule of its damages and pressure sum psum = p_i + p_j [Mbar] cuts it.
 pure logical function pair_cut(rule, i, j, psum)
  type(pair_rule), intent(in) :: rule
  integer, intent(in) :: i, j
  real(dp), intent(in) :: psum
  integer(i8) :: at
  pair_cut = .false.
  if (rule%contact%active) pair_cut = contact_pair(rule%contact, i, j) > 0.0_dp
  if (pair_cut .or. .not. rule%damage) return
  pair_cut = separated(rule%separation, rule%dmg(i), rule%dmg(j), psum)
  if (pair_cut .or. .not. rule%bonds) return
  at = bond_entry(rule, i, rule%key(j))
  if (at > 0) pair_cut = mod(rule%bond(at), 2_i8) == 1
 end function pair_cut

 !> The separation rule of a pair of damages di, dj and pressure sum psum [Mbar]: true when
 !! a fully damaged particle leaves the pair's sums.
 pure logical function separated(separation, di, dj, psum)
  integer, intent(in) :: separation
  real(dp), intent(in) :: di, dj, psum
  separated = .false.
  if (di < 1.0_dp .and. dj < 1.0_dp) return
  select case (separation)
  case (damage_separation_pressure_sum)
   separated = psum < 0.0_dp
  case (damage_separation_exclude)
   separated = .true.
  end select
 end function separated

 !> Index in rule%bond of particle i's bond with the partner of key `key` (0: no bond);
 !! a binary search of its ascending entries.
 pure integer(i8) function bond_entry(rule, i, key)
  type(pair_rule), intent(in) :: rule
  integer, intent(in) :: i
  integer(i8), intent(in) :: key
  integer(i8) :: lo, hi, mid, kmid
  bond_entry = 0
  lo = rule%bstart(i) + 1
  hi = rule%bstart(i+1)
  do while (lo <= hi)
   mid = (lo + hi)/2
   kmid = rule%bond(mid)/2
   if (kmid == key) then
    bond_entry = mid
    return
   elseif (kmid < key) then
    lo = mid + 1
   else
    hi = mid - 1
   endif
  enddo
 end function bond_entry

end module damage_pairs
