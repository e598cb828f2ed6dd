// writer_thread.c - a ring of blocks worked in order on a second thread (writer_thread.h).
#include "writer_thread.h"

#include <pthread.h>
#include <signal.h>
#include <stdlib.h>

struct out_thread {
  int nslot, sync;
  out_thread_work work;
  void* ctx;
  long submitted, done;         // blocks handed over, and worked; slot of block k: k % nslot
  int running, closing;
  pthread_t th;
  pthread_mutex_t lock;
  pthread_cond_t changed;
};

static void* worker(void* arg) {
  out_thread* q = arg;
  pthread_mutex_lock(&q->lock);
  for (;;) {
    while (q->done == q->submitted && !q->closing) pthread_cond_wait(&q->changed, &q->lock);
    if (q->done == q->submitted) break;  // closing, and nothing left
    int slot = (int)(q->done % q->nslot);
    pthread_mutex_unlock(&q->lock);
    q->work(q->ctx, slot);
    pthread_mutex_lock(&q->lock);
    q->done++;
    pthread_cond_broadcast(&q->changed);
  }
  pthread_mutex_unlock(&q->lock);
  return NULL;
}

out_thread* out_thread_new(int nslot, int sync, out_thread_work work, void* ctx) {
  out_thread* q = calloc(1, sizeof *q);
  if (!q) return NULL;
  q->nslot = nslot < 2 ? 2 : nslot;
  q->sync = sync;
  q->work = work;
  q->ctx = ctx;
  pthread_mutex_init(&q->lock, NULL);
  pthread_cond_init(&q->changed, NULL);
  return q;
}

int out_thread_slot(out_thread* q, int ahead) {
  pthread_mutex_lock(&q->lock);
  while (q->submitted + ahead - q->done >= q->nslot) pthread_cond_wait(&q->changed, &q->lock);
  int slot = (int)((q->submitted + ahead) % q->nslot);
  pthread_mutex_unlock(&q->lock);
  return slot;
}

// the thread, started with every signal blocked: a stop signal (SIGINT, SIGTERM) reaches the
// caller's thread, whose loop looks at it, and a closed pipe's SIGPIPE becomes the write's
// EPIPE; false when it cannot be started
static int start(out_thread* q) {
  sigset_t all, old;
  sigfillset(&all);
  pthread_sigmask(SIG_BLOCK, &all, &old);
  q->closing = 0;
  q->running = pthread_create(&q->th, NULL, worker, q) == 0;
  pthread_sigmask(SIG_SETMASK, &old, NULL);
  return q->running;
}

long out_thread_submit(out_thread* q) {
  long job = q->submitted;  // only the caller's thread changes it
  if (q->sync || (!q->running && !start(q))) {
    // on the caller's thread; the lock orders it after the blocks the thread worked
    pthread_mutex_lock(&q->lock);
    while (q->done != q->submitted) pthread_cond_wait(&q->changed, &q->lock);
    pthread_mutex_unlock(&q->lock);
    q->work(q->ctx, (int)(q->submitted % q->nslot));
    pthread_mutex_lock(&q->lock);
    q->submitted++;
    q->done++;
    pthread_mutex_unlock(&q->lock);
    return job;
  }
  pthread_mutex_lock(&q->lock);
  q->submitted++;
  pthread_cond_broadcast(&q->changed);
  pthread_mutex_unlock(&q->lock);
  return job;
}

void out_thread_wait(out_thread* q, long job) {
  pthread_mutex_lock(&q->lock);
  while (q->done <= job) pthread_cond_wait(&q->changed, &q->lock);
  pthread_mutex_unlock(&q->lock);
}

void out_thread_join(out_thread* q) {
  if (!q || !q->running) return;
  pthread_mutex_lock(&q->lock);
  q->closing = 1;
  pthread_cond_broadcast(&q->changed);
  pthread_mutex_unlock(&q->lock);
  pthread_join(q->th, NULL);
  q->running = 0;
}

void out_thread_free(out_thread* q) {
  if (!q) return;
  out_thread_join(q);
  pthread_mutex_destroy(&q->lock);
  pthread_cond_destroy(&q->changed);
  free(q);
}
