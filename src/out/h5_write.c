// h5_write.c - run.h5: the doubles themselves, column by column, in chunks (h5_write.h).
#define _DEFAULT_SOURCE  // madvise's MADV_HUGEPAGE
#include "h5_write.h"

#include <hdf5.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "stage.h"
#include "writer_thread.h"

// rows per chunk: 4096 doubles = 32 KiB per column, in HDF5's recommended chunk range, and
// the rows buffered before the columns are written (no I/O between)
#define H5_CHUNK 4096
// columns transposed together at a flush: 8 x 4096 doubles (256 KiB) stay in cache while the
// rows are read in order
#define H5_BLOCK 8
// blocks of rows per group: one filled while the file's writer thread (writer_thread.h)
// transposes and writes the other
#define H5_NSLOT 2
#define H5_MAXGROUP 8
// jobs queued at most: the setup's own (each group's, an attribute for each option, joint and
// override of the run) wait behind the creation of the muscles' datasets (the cat's 500: 35 ms)
// without holding the caller up; with 16 the cat's run waited 60-110 ms there
#define H5_NJOB 256

// Debian's libhdf5 is the serial build, not thread-safe: the runs of a sweep on several
// threads take turns inside it. The only process-wide state here, and it is HDF5's.
static pthread_mutex_t h5_lock = PTHREAD_MUTEX_INITIALIZER;

// inside HDF5: its error printing off (errors come back as our messages, not its stack dump)
// and put back after, so that a program using HDF5 itself keeps its own setting
typedef struct {
  H5E_auto2_t fn;
  void* data;
} h5_quiet;

static h5_quiet h5_enter(void) {
  pthread_mutex_lock(&h5_lock);
  h5_quiet q = {NULL, NULL};
  H5Eget_auto2(H5E_DEFAULT, &q.fn, &q.data);
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
  return q;
}

static void h5_leave(h5_quiet q) {
  H5Eset_auto2(H5E_DEFAULT, q.fn, q.data);
  pthread_mutex_unlock(&h5_lock);
}

typedef struct h5_group {
  hid_t grp;
  int ncol;
  char* name;                   // the group's name, then its columns' names and units, for the
  const char** names;           // thread that makes it (ncol)
  const char** units;           //                                            (ncol)
  int make_failed;              // (the thread's) the group or a dataset could not be made
  hid_t* ds;                    // one dataset per column                     (ncol)
  int rows;                     // rows per block: the file's chunk
  double* buf[H5_NSLOT];        // row-major, as the rows come: buf[row * ncol + c] (rows x ncol)
  int nbuf[H5_NSLOT];           // rows in each block
  long job[H5_NSLOT];           // the job that writes each block, -1 when none is pending
  int slot;                     // the block being filled
  // the thread's side, read by the caller only after a join
  double* cols;                 // H5_BLOCK columns of a block, transposed for writing (H5_BLOCK x rows)
  hsize_t nrows;                // rows written
} h5_group;

// a job handed to the thread, in the order of the calls that made it: the file's objects are
// made and its attributes written there too (about 600 datasets for the cat, 48 ms), so that
// the run steps meanwhile, and each lies in the file where the calls' order puts it; a group's
// blocks are touched (JOB_TOUCH) before its datasets are made, since the caller needs block 1
// as soon as block 0 is full (the cat's muscles: 33 ms into the run, before their datasets are)
enum { JOB_BLOCK, JOB_TOUCH, JOB_GROUP, JOB_ATTR, JOB_ATTR_NUM };
typedef struct {
  int kind;
  int group, slot;              // JOB_BLOCK: which group's block; JOB_TOUCH and JOB_GROUP: which group
  char* key;                    // JOB_ATTR*: the attribute's name and text (one allocation, the
  const char* value;            // caller's: freed when the slot is next used, or at the close)
  double num;                   // JOB_ATTR_NUM: its value
} h5_job;

struct h5_out {
  hid_t file;
  int gzip, sync;
  int direct;                   // chunks written as they are (no filter, native doubles little-endian)
  hsize_t chunk;                // rows per chunk on disk: at most H5_CHUNK, the run's rows in equal chunks
  hsize_t expect;               // the rows expected (0: unknown): the datasets' size from the start
  int ngroup;
  h5_group group[H5_MAXGROUP];
  // one writer thread for the file, its jobs in the order they were made (the objects, the
  // attributes, the blocks as they filled up): the file's bytes (where each object and chunk
  // lies) never depend on the thread's timing
  out_thread* thread;
  h5_job jobs[H5_NJOB];
  int failed;                   // an allocation failed (a job never made): the close reports it
  int write_failed;             // (the thread's) a write failed
  char* path;
};

static void work(void* ctx, int slot);

// a block of rows: on huge pages where the kernel offers them, since a group's block is tens of
// MB (the cat's muscles: 16 MB) and otherwise thousands of first-touch page faults
static double* rows_alloc(size_t n) {
  size_t bytes = n * sizeof(double);
#ifdef MADV_HUGEPAGE
  const size_t huge = (size_t)2 << 20;
  if (bytes >= huge) {
    void* p = NULL;
    if (posix_memalign(&p, huge, bytes)) return NULL;
    madvise(p, bytes, MADV_HUGEPAGE);  // a hint: without it, ordinary pages
    return p;
  }
#endif
  return malloc(bytes);
}

h5_out* h5_out_open(out_stage* st, const char* path, int gzip, long nrows, diag* err) {
  const char* tmp = out_stage_external(st, path, err);
  if (!tmp) return NULL;
  h5_out* h = calloc(1, sizeof *h);
  if (!h || !(h->path = strdup(path))) {
    free(h);
    diag_set(err, path, 0, "out of memory");
    return NULL;
  }
  h->gzip = gzip;
  // the run's rows in chunks of nearly equal size: a last chunk is stored whole, however few
  // of its rows are used (the cat's 60001 rows: 15 chunks of 4001 rows, not 14 of 4096 and
  // one of 2657 in 4096, 2.4 % of the file unused)
  long nchunk = nrows > 0 ? (nrows + H5_CHUNK - 1) / H5_CHUNK : 1;
  h->chunk = nrows > 0 ? (hsize_t)((nrows + nchunk - 1) / nchunk) : H5_CHUNK;
  h->expect = nrows > 0 ? (hsize_t)nrows : 0;
  h5_quiet q = h5_enter();
  // the stage's empty temporary made again by HDF5, exclusively (O_EXCL: whatever might be put
  // in its place is refused, not followed): opened with O_TRUNC instead, ext4 takes the file
  // for one replaced by truncation and starts writing all of it back at its close (its
  // auto_da_alloc), 0.1 s of the cat's run spent in close()
  unlink(tmp);
  // HDF5 1.10's file format (h5py and every reader since 2016 read it): its chunk index for
  // a growable 1-D dataset is an extensible array, not 1.8's B-tree, which costs the cat's
  // 640 columns less to make and to write (a bench of the cat's layout: 12 % of the writer's time)
  hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_libver_bounds(fapl, H5F_LIBVER_V110, H5F_LIBVER_V110);
  // and no clock in the root group's header, which this format would give it (four times to
  // the second): the same run gives the same file
  hid_t fcpl = H5Pcreate(H5P_FILE_CREATE);
  H5Pset_obj_track_times(fcpl, 0);
  h->file = H5Fcreate(tmp, H5F_ACC_EXCL, fcpl, fapl);
  H5Pclose(fcpl);
  H5Pclose(fapl);
  h->direct = gzip == 0 && H5Tequal(H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE) > 0;
  h5_leave(q);
  if (h->file < 0) {
    diag_set(err, path, 0, "cannot create the HDF5 file");
    free(h->path);
    free(h);
    return NULL;
  }
  return h;
}

// the ring of jobs, made at the first one (h5_out_sync has been called by then); false, with
// the close to report it, when out of memory
static int have_thread(h5_out* h) {
  if (!h->thread) h->thread = out_thread_new(H5_NJOB, h->sync, work, h);
  if (!h->thread) h->failed = 1;
  return h->thread != NULL;
}

// the job the caller fills next, once the thread is done with its slot (whose text is freed
// then); NULL without a thread
static h5_job* job_next(h5_out* h) {
  if (!have_thread(h)) return NULL;
  h5_job* j = &h->jobs[out_thread_slot(h->thread, 0)];
  free(j->key);
  memset(j, 0, sizeof *j);
  return j;
}

static void attr_str(hid_t obj, const char* key, const char* value) {
  // variable-length UTF-8: h5py reads it back as str, not bytes
  hid_t ty = H5Tcopy(H5T_C_S1);
  H5Tset_size(ty, H5T_VARIABLE);
  H5Tset_cset(ty, H5T_CSET_UTF8);
  hid_t sp = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(obj, key, ty, sp, H5P_DEFAULT, H5P_DEFAULT);
  if (a >= 0) {
    H5Awrite(a, ty, &value);
    H5Aclose(a);
  }
  H5Sclose(sp);
  H5Tclose(ty);
}

static void attr_num(hid_t obj, const char* key, double value) {
  hid_t sp = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(obj, key, H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT);
  if (a >= 0) {
    H5Awrite(a, H5T_NATIVE_DOUBLE, &value);
    H5Aclose(a);
  }
  H5Sclose(sp);
}

int h5_out_group(h5_out* h, const char* name, int ncol, const char* const* names, const char* const* units,
                 diag* err) {
  if (h->ngroup == H5_MAXGROUP) return diag_set(err, h->path, 0, "too many groups");
  h5_group* g = &h->group[h->ngroup];
  memset(g, 0, sizeof *g);
  g->ncol = ncol;
  g->grp = -1;
  g->ds = malloc(sizeof *g->ds * (size_t)ncol);
  g->rows = (int)h->chunk;
  for (int k = 0; k < H5_NSLOT; k++) g->buf[k] = rows_alloc((size_t)ncol * (size_t)g->rows);
  g->cols = malloc(sizeof(double) * H5_BLOCK * (size_t)g->rows);
  for (int k = 0; k < H5_NSLOT; k++) g->job[k] = -1;
  // the names the thread makes the objects with, copied: the caller's may not outlive the call
  size_t text = strlen(name) + 1;
  for (int c = 0; c < ncol; c++) text += strlen(names[c]) + 1 + (units[c] ? strlen(units[c]) + 1 : 0);
  g->name = malloc(text);
  g->names = malloc(sizeof *g->names * 2 * (size_t)ncol);
  if (!g->ds || !g->buf[H5_NSLOT - 1] || !g->buf[0] || !g->cols || !g->name || !g->names || !have_thread(h)) {
    free(g->ds);
    for (int k = 0; k < H5_NSLOT; k++) free(g->buf[k]);
    free(g->cols);
    free(g->name);
    free(g->names);
    return diag_set(err, h->path, 0, "out of memory");
  }
  for (int c = 0; c < ncol; c++) g->ds[c] = -1;
  g->units = g->names + ncol;
  char* p = stpcpy(g->name, name) + 1;
  for (int c = 0; c < ncol; c++) {
    g->names[c] = p;
    p = stpcpy(p, names[c]) + 1;
    g->units[c] = NULL;
    if (units[c]) {
      g->units[c] = p;
      p = stpcpy(p, units[c]) + 1;
    }
  }
  h->ngroup++;  // from here on, the close frees it
  h5_job* j = job_next(h);
  j->kind = JOB_TOUCH;
  j->group = h->ngroup - 1;
  long touched = out_thread_submit(h->thread);
  for (int k = 1; k < H5_NSLOT; k++) g->job[k] = touched;  // blocks 1.. are the thread's till then
  j = job_next(h);
  j->kind = JOB_GROUP;
  j->group = h->ngroup - 1;
  out_thread_submit(h->thread);
  return h->ngroup - 1;
}

// on the file's writer thread: group k and its datasets; a failure is the close's to report
static void make_group(h5_out* h, int k) {
  h5_group* g = &h->group[k];
  h5_quiet q = h5_enter();
  // the columns listed in the CSV files' order (h5py iterates by creation order when tracked)
  hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
  H5Pset_link_creation_order(gcpl, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
  // no modification times in the objects' headers: the same run gives the same file
  H5Pset_obj_track_times(gcpl, 0);
  g->grp = H5Gcreate2(h->file, g->name, H5P_DEFAULT, gcpl, H5P_DEFAULT);
  H5Pclose(gcpl);
  // the run's size from the start when known, growable past it (and cut to the rows written at
  // the close): no change of extent at each block
  hsize_t dim = h->expect, maxdim = H5S_UNLIMITED, chunk = h->chunk;
  hid_t sp = H5Screate_simple(1, &dim, &maxdim);
  hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(dcpl, 1, &chunk);
  H5Pset_obj_track_times(dcpl, 0);
  if (h->gzip > 0) {
    H5Pset_shuffle(dcpl);
    H5Pset_deflate(dcpl, (unsigned)h->gzip);
  }
  int rc = g->grp < 0 ? -1 : 0;
  // whole chunks are written at once: HDF5's chunk cache (1 MiB per dataset by default, a
  // few hundred MB for the cat's columns) would only hold them back, so it is off
  hid_t dapl = H5Pcreate(H5P_DATASET_ACCESS);
  H5Pset_chunk_cache(dapl, 0, 0, 1.0);
  for (int c = 0; c < g->ncol && !rc; c++) {
    g->ds[c] = H5Dcreate2(g->grp, g->names[c], H5T_IEEE_F64LE, sp, H5P_DEFAULT, dcpl, dapl);
    if (g->ds[c] < 0) rc = -1;
    else if (g->units[c]) attr_str(g->ds[c], "unit", g->units[c]);
  }
  H5Pclose(dapl);
  H5Pclose(dcpl);
  H5Sclose(sp);
  h5_leave(q);
  if (rc) g->make_failed = 1;
}

// on the file's writer thread: the other blocks' pages touched, off the caller's thread: a
// first touch costs a page fault each 4 KiB (about 6 us on a virtual machine: 0.1 s for the
// cat's 20 MB block), and the caller, which fills block 0 meanwhile, waits for this job before
// its first use of them
static void touch_group(h5_out* h, int k) {
  h5_group* g = &h->group[k];
  for (int s = 1; s < H5_NSLOT; s++) memset(g->buf[s], 0, sizeof(double) * (size_t)g->ncol * (size_t)g->rows);
  memset(g->cols, 0, sizeof(double) * H5_BLOCK * (size_t)g->rows);
}

// on the file's writer thread: a group's block of rows, appended to its datasets
static void flush_block(h5_out* h, int k, int slot) {
  h5_group* g = &h->group[k];
  const double* buf = g->buf[slot];
  const int nbuf = g->nbuf[slot];
  if (nbuf == 0) return;
  hsize_t start = g->nrows, count = (hsize_t)nbuf, size = g->nrows + count;
  h5_quiet q = h5_enter();
  hid_t mem = H5Screate_simple(1, &count, NULL);
  for (int c0 = 0; c0 < g->ncol; c0 += H5_BLOCK) {
    int nb = g->ncol - c0 < H5_BLOCK ? g->ncol - c0 : H5_BLOCK;
    for (int r = 0; r < nbuf; r++) {
      const double* row = buf + (size_t)r * (size_t)g->ncol + (size_t)c0;
      for (int b = 0; b < nb; b++) g->cols[(size_t)b * (size_t)g->rows + (size_t)r] = row[b];
    }
    for (int b = 0; b < nb; b++) {
      hid_t ds = g->ds[c0 + b];
      double* col = g->cols + (size_t)b * (size_t)g->rows;
      if (ds < 0 || (size > h->expect && H5Dset_extent(ds, &size) < 0)) {
        h->write_failed = 1;
        continue;
      }
      if (h->direct) {
        // the block is a whole chunk of the column, already in the file's type: written as it
        // is, without HDF5's selection and copy (a short last block padded with zeros)
        memset(col + nbuf, 0, sizeof *col * (size_t)(g->rows - nbuf));
        if (H5Dwrite_chunk(ds, H5P_DEFAULT, 0, &start, sizeof *col * (size_t)g->rows, col) < 0) h->write_failed = 1;
        continue;
      }
      hid_t fs = H5Dget_space(ds);
      if (H5Sselect_hyperslab(fs, H5S_SELECT_SET, &start, NULL, &count, NULL) < 0 ||
          H5Dwrite(ds, H5T_NATIVE_DOUBLE, mem, fs, H5P_DEFAULT, col) < 0)
        h->write_failed = 1;
      H5Sclose(fs);
    }
  }
  H5Sclose(mem);
  h5_leave(q);
  g->nrows = size;
}

// the thread's side of a job (or the caller's, synchronous)
static void work(void* ctx, int slot) {
  h5_out* h = ctx;
  const h5_job* j = &h->jobs[slot];
  if (j->kind == JOB_BLOCK) {
    flush_block(h, j->group, j->slot);
  } else if (j->kind == JOB_TOUCH) {
    touch_group(h, j->group);
  } else if (j->kind == JOB_GROUP) {
    make_group(h, j->group);
  } else {
    h5_quiet q = h5_enter();
    if (j->kind == JOB_ATTR) attr_str(h->file, j->key, j->value);
    else attr_num(h->file, j->key, j->num);
    h5_leave(q);
  }
}

// the block of group k being filled, to the thread; the next block once the thread is done
// with it
static void group_submit(h5_out* h, int k) {
  h5_group* g = &h->group[k];
  h5_job* j = job_next(h);
  if (!j) {  // never made: the close reports it
    g->nbuf[g->slot] = 0;
    return;
  }
  j->kind = JOB_BLOCK;
  j->group = k;
  j->slot = g->slot;
  g->job[g->slot] = out_thread_submit(h->thread);
  g->slot = (g->slot + 1) % H5_NSLOT;
  if (g->job[g->slot] >= 0) out_thread_wait(h->thread, g->job[g->slot]);
  g->job[g->slot] = -1;
  g->nbuf[g->slot] = 0;
}

double* h5_out_row_begin(h5_out* h, int g) {
  if (g < 0 || g >= h->ngroup) return NULL;
  h5_group* gr = &h->group[g];
  return gr->buf[gr->slot] + (size_t)gr->nbuf[gr->slot] * (size_t)gr->ncol;
}

void h5_out_row_done(h5_out* h, int g) {
  if (g < 0 || g >= h->ngroup) return;
  h5_group* gr = &h->group[g];
  if (++gr->nbuf[gr->slot] == gr->rows) group_submit(h, g);
}

void h5_out_row(h5_out* h, int g, const double* row) {
  double* p = h5_out_row_begin(h, g);
  if (!p) return;
  memcpy(p, row, sizeof(double) * (size_t)h->group[g].ncol);
  h5_out_row_done(h, g);
}

void h5_out_sync(h5_out* h, int sync) { h->sync = sync; }

// an attribute's job: its name and text copied, since the thread writes it later
static void attr_job(h5_out* h, int kind, const char* key, const char* value, double num) {
  size_t nk = strlen(key) + 1, nv = value ? strlen(value) + 1 : 0;
  char* text = malloc(nk + nv);
  h5_job* j = text ? job_next(h) : NULL;
  if (!j) {
    free(text);
    h->failed = 1;
    return;
  }
  j->kind = kind;
  j->key = text;
  memcpy(text, key, nk);
  if (value) j->value = memcpy(text + nk, value, nv);
  j->num = num;
  out_thread_submit(h->thread);
}

void h5_out_attr(h5_out* h, const char* key, const char* value) { attr_job(h, JOB_ATTR, key, value ? value : "", 0); }

void h5_out_attr_num(h5_out* h, const char* key, double value) { attr_job(h, JOB_ATTR_NUM, key, NULL, value); }

// the thread joined (an aborted run's jobs still being worked first), and every object
// closed
static int close_all(h5_out* h) {
  out_thread_free(h->thread);
  h->thread = NULL;
  int bad = h->failed || h->write_failed;
  h5_quiet q = h5_enter();
  for (int k = 0; k < h->ngroup; k++) {
    h5_group* g = &h->group[k];
    // a run that wrote fewer rows than it expected: its datasets cut to the rows written
    for (int c = 0; c < g->ncol; c++)
      if (g->ds[c] >= 0 && g->nrows < h->expect && H5Dset_extent(g->ds[c], &g->nrows) < 0) bad = 1;
    for (int c = 0; c < g->ncol; c++)
      if (g->ds[c] >= 0 && H5Dclose(g->ds[c]) < 0) bad = 1;
    if (g->grp >= 0 && H5Gclose(g->grp) < 0) bad = 1;
  }
  if (H5Fclose(h->file) < 0) bad = 1;
  h5_leave(q);
  for (size_t s = 0; s < sizeof h->jobs / sizeof h->jobs[0]; s++) free(h->jobs[s].key);
  return bad;
}

// what close_all leaves: the groups' memory, the path, the file's own
static void free_all(h5_out* h) {
  for (int k = 0; k < h->ngroup; k++) {
    h5_group* g = &h->group[k];
    free(g->ds);
    for (int s = 0; s < H5_NSLOT; s++) free(g->buf[s]);
    free(g->cols);
    free(g->name);
    free(g->names);
  }
  free(h->path);
  free(h);
}

int h5_out_close(h5_out* h, diag* err) {
  if (!h) return 0;
  for (int k = 0; k < h->ngroup && h->thread; k++)
    if (h->group[k].nbuf[h->group[k].slot] > 0) group_submit(h, k);
  int bad = close_all(h);
  const h5_group* unmade = NULL;  // the first group that could not be made: the reason
  for (int k = 0; k < h->ngroup && !unmade; k++)
    if (h->group[k].make_failed) unmade = &h->group[k];
  if (unmade) diag_set(err, h->path, 0, "cannot create the group '%s' of the HDF5 file", unmade->name);
  else if (bad) diag_set(err, h->path, 0, "write failed (HDF5)");
  free_all(h);
  return bad || unmade ? -1 : 0;
}

void h5_out_free(h5_out* h) {
  if (!h) return;
  close_all(h);
  free_all(h);
}
