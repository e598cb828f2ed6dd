// writer_thread.h - a writer's second thread: the blocks of a ring, filled by the caller,
// worked (formatted, written) in order on a thread of their own, so that the writing of a
// run's outputs overlaps its simulation.
//
// The ring has nslot blocks, which the caller owns and names by index: it fills the block
// out_thread_slot gives it, hands it over with out_thread_submit, and fills the next one
// while the thread works (work(ctx, slot), one block at a time, in the order submitted).
// out_thread_slot waits while every block is still being worked: the queue is bounded, and
// no memory is allocated per block. One thread per ring, started at the first submit; if it
// cannot be started, or the ring was made synchronous, submit works the block itself, so
// that the bytes written never depend on the thread or its timing.
#ifndef SINEW_WRITER_THREAD_H_
#define SINEW_WRITER_THREAD_H_

typedef struct out_thread out_thread;
typedef void (*out_thread_work)(void* ctx, int slot);

// A ring of nslot (2 or more) blocks, worked by work; sync: on the caller's thread. NULL when
// out of memory.
out_thread* out_thread_new(int nslot, int sync, out_thread_work work, void* ctx);
// The index of the block ahead blocks after the one the caller fills now (0: that one; ahead
// < nslot), once the thread is done with it.
int out_thread_slot(out_thread* q, int ahead);
// Hand the block the caller fills (out_thread_slot(q, 0)) to the thread; returns its number
// (0, 1, 2, ... in the order handed over).
long out_thread_submit(out_thread* q);
// Wait until the block numbered job is worked.
void out_thread_wait(out_thread* q, long job);
// Wait until every block submitted is worked, and end the thread (a later submit starts it
// again). After it, whatever work wrote is the caller's to read.
void out_thread_join(out_thread* q);
// Join, and free. Safe on NULL.
void out_thread_free(out_thread* q);

#endif  // SINEW_WRITER_THREAD_H_
