#pragma once
// One BLAS thread unless the user asks for more. Debian's BLAS is OpenBLAS (pthreads), which
// starts a thread per core for every dense kernel; the sparse factorizations of MUMPS and
// UMFPACK call it for their fronts. The program is sequential and is often run beside other
// jobs (three wear runs on two cores): there OpenBLAS's threads wait on each other, and one
// Newton solve of the paper-size wear step took 24.2 s with MUMPS against 3.0 s with one thread
// (docs/wear.md, "The paper's size"). OPENBLAS_NUM_THREADS or OMP_NUM_THREADS, when set, win.

namespace delassus {

// Sets OpenBLAS to one thread (through openblas_set_num_threads, looked up at run time, so any
// other BLAS is left alone) unless OPENBLAS_NUM_THREADS or OMP_NUM_THREADS is set. Returns
// whether it did.
bool use_one_blas_thread_unless_asked();

}  // namespace delassus
