!> Symmetric tensors in Voigt order (xx, yy, zz, xy, yz, xz): products with vectors and full
!! tensors, and the full 3 x 3 form.
module utils_tensor
 use sph_kinds, only: dp
 implicit none
 private
 public :: voigt_dot, voigt_contract, full_tensor

contains

 !> Product T.g of a symmetric tensor in Voigt order with a vector.
 pure function voigt_dot(t, g) result(tg)
  real(dp), intent(in) :: t(6), g(3)
  real(dp) :: tg(3)
  tg(1) = t(1)*g(1) + t(4)*g(2) + t(6)*g(3)
  tg(2) = t(4)*g(1) + t(2)*g(2) + t(5)*g(3)
  tg(3) = t(6)*g(1) + t(5)*g(2) + t(3)*g(3)
 end function voigt_dot

 !> Contraction T : L of a symmetric tensor in Voigt order with a full 3 x 3 tensor L(a,b).
 pure function voigt_contract(t, l) result(tl)
  real(dp), intent(in) :: t(6), l(3,3)
  real(dp) :: tl
  tl = t(1)*l(1,1) + t(2)*l(2,2) + t(3)*l(3,3) + t(4)*(l(1,2) + l(2,1)) &
       + t(5)*(l(2,3) + l(3,2)) + t(6)*(l(1,3) + l(3,1))
 end function voigt_contract

 !> Full symmetric 3x3 tensor of a Voigt array.
 pure function full_tensor(sv) result(t)
  real(dp), intent(in) :: sv(6)
  real(dp) :: t(3,3)
  t = reshape([sv(1), sv(4), sv(6), sv(4), sv(2), sv(5), sv(6), sv(5), sv(3)], [3, 3])
 end function full_tensor

end module utils_tensor
