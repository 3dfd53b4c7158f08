/* BLAS threads of a run. OpenBLAS picks its thread count from the CPUs it may use when it
 * loads, and a multi-threaded LU sums in another order than a single-threaded one: the same
 * case would differ in the last bits between `doline run` on a free machine and a rank that
 * mpirun bound to one core. A run therefore fixes the count itself: [case] threads when
 * > 0, otherwise 1 (the BEM systems of a run are small enough that one thread costs little).
 * OpenBLAS is found at run time (dlsym), so that the program does not link it directly and
 * works unchanged with another BLAS (which then keeps its own setting). */
#define _GNU_SOURCE
#include <dlfcn.h>

#include "run.h"

int run_set_blas_threads(int n)
{
  void (*set)(int) = (void (*)(int))dlsym(RTLD_DEFAULT, "openblas_set_num_threads");
  if (!set)
    return 0;
  set(n > 0 ? n : 1);
  return 1;
}
