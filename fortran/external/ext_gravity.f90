!> External gravity: the uniform acceleration g [cm/us^2] added to every particle's
!! dv/dt (sphinxpy/physics/gravity.py books its potential energy -sum m g.x).
module ext_gravity
 use sph_kinds, only: dp, min_parallel
 implicit none
 private
 public :: add_gravity

contains

 !> a_i += g for n particles [cm/us^2].
 subroutine add_gravity(n, g, a)
  integer, intent(in) :: n
  real(dp), intent(in) :: g(3)
  real(dp), intent(inout) :: a(3,n)
  integer :: i
  !$omp parallel do default(none) schedule(static) if(n >= min_parallel) shared(n, g, a)
  do i = 1, n
   a(:,i) = a(:,i) + g
  enddo
  !$omp end parallel do
 end subroutine add_gravity

end module ext_gravity
