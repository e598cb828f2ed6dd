// h5_write.c - run.h5: the doubles themselves, column by column, in chunks (h5_write.h).
#include "h5_write.h"

#include <hdf5.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "stage.h"
#include "writer_thread.h"

// rows per chunk: 4096 doubles = 32 KiB per column, in HDF5's recommended chunk range, and
// the rows buffered before the columns are written (no I/O between)
#define H5_CHUNK 4096
// columns transposed together at a flush: 8 x 4096 doubles (256 KiB) stay in cache while the
// rows are read in order
#define H5_BLOCK 8
// blocks of rows per group: one filled while the group's writer thread (writer_thread.h)
// transposes and writes the other
#define H5_NSLOT 2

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
  hid_t* ds;                    // one dataset per column                     (ncol)
  double* buf[H5_NSLOT];        // row-major, as the rows come: buf[row * ncol + c] (H5_CHUNK x ncol)
  int nbuf[H5_NSLOT];           // rows in each block
  int slot;                     // the block being filled
  out_thread* thread;           // writes the full blocks, in order
  // the thread's side, read by the caller only after a join
  double* cols;                 // H5_BLOCK columns of a block, transposed for writing (H5_BLOCK x H5_CHUNK)
  hsize_t nrows;                // rows written
  int failed;                   // a write failed
} h5_group;

struct h5_out {
  hid_t file;
  int gzip;
  hsize_t chunk;                // rows per chunk on disk: H5_CHUNK, or the run's rows if fewer
  int ngroup;
  h5_group group[8];
  int failed;                   // an allocation or a group failed: the close reports it
  char* path;
};

static void flush_block(void* ctx, int slot);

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
  h->chunk = nrows > 0 && nrows < H5_CHUNK ? (hsize_t)nrows : H5_CHUNK;
  h5_quiet q = h5_enter();
  h->file = H5Fcreate(tmp, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  h5_leave(q);
  if (h->file < 0) {
    diag_set(err, path, 0, "cannot create the HDF5 file");
    free(h->path);
    free(h);
    return NULL;
  }
  return h;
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

int h5_out_group(h5_out* h, const char* name, int ncol, const char* const* names, const char* const* units,
                 diag* err) {
  if (h->ngroup == (int)(sizeof h->group / sizeof h->group[0])) return diag_set(err, h->path, 0, "too many groups");
  h5_group* g = &h->group[h->ngroup];
  memset(g, 0, sizeof *g);
  g->ncol = ncol;
  g->ds = calloc((size_t)ncol, sizeof *g->ds);
  for (int k = 0; k < H5_NSLOT; k++) g->buf[k] = malloc(sizeof(double) * (size_t)ncol * H5_CHUNK);
  g->cols = malloc(sizeof(double) * H5_BLOCK * H5_CHUNK);
  g->thread = out_thread_new(H5_NSLOT, 0, flush_block, g);
  if (!g->ds || !g->buf[H5_NSLOT - 1] || !g->buf[0] || !g->cols || !g->thread) {
    free(g->ds);
    for (int k = 0; k < H5_NSLOT; k++) free(g->buf[k]);
    free(g->cols);
    out_thread_free(g->thread);
    return diag_set(err, h->path, 0, "out of memory");
  }
  h->ngroup++;  // from here on, the close frees it
  int rc = 0;
  h5_quiet q = h5_enter();
  // the columns listed in the CSV files' order (h5py iterates by creation order when tracked)
  hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
  H5Pset_link_creation_order(gcpl, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
  g->grp = H5Gcreate2(h->file, name, H5P_DEFAULT, gcpl, H5P_DEFAULT);
  H5Pclose(gcpl);
  hsize_t dim = 0, maxdim = H5S_UNLIMITED, chunk = h->chunk;
  hid_t sp = H5Screate_simple(1, &dim, &maxdim);
  hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(dcpl, 1, &chunk);
  if (h->gzip > 0) {
    H5Pset_shuffle(dcpl);
    H5Pset_deflate(dcpl, (unsigned)h->gzip);
  }
  for (int c = 0; c < ncol; c++) g->ds[c] = -1;
  if (g->grp < 0) rc = -1;
  // whole chunks are written at once: HDF5's chunk cache (1 MiB per dataset by default, a
  // few hundred MB for the cat's columns) would only hold them back, so it is off
  hid_t dapl = H5Pcreate(H5P_DATASET_ACCESS);
  H5Pset_chunk_cache(dapl, 0, 0, 1.0);
  for (int c = 0; c < ncol && !rc; c++) {
    g->ds[c] = H5Dcreate2(g->grp, names[c], H5T_IEEE_F64LE, sp, H5P_DEFAULT, dcpl, dapl);
    if (g->ds[c] < 0) rc = -1;
    else if (units[c]) attr_str(g->ds[c], "unit", units[c]);
  }
  H5Pclose(dapl);
  H5Pclose(dcpl);
  H5Sclose(sp);
  h5_leave(q);
  if (rc) return diag_set(err, h->path, 0, "cannot create the group '%s' of the HDF5 file", name);
  return h->ngroup - 1;
}

// on the group's writer thread: block slot of its rows, appended to its datasets
static void flush_block(void* ctx, int slot) {
  h5_group* g = ctx;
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
      for (int b = 0; b < nb; b++) g->cols[(size_t)b * H5_CHUNK + (size_t)r] = row[b];
    }
    for (int b = 0; b < nb; b++) {
      hid_t ds = g->ds[c0 + b];
      if (ds < 0 || H5Dset_extent(ds, &size) < 0) {
        g->failed = 1;
        continue;
      }
      hid_t fs = H5Dget_space(ds);
      if (H5Sselect_hyperslab(fs, H5S_SELECT_SET, &start, NULL, &count, NULL) < 0 ||
          H5Dwrite(ds, H5T_NATIVE_DOUBLE, mem, fs, H5P_DEFAULT, g->cols + (size_t)b * H5_CHUNK) < 0)
        g->failed = 1;
      H5Sclose(fs);
    }
  }
  H5Sclose(mem);
  h5_leave(q);
  g->nrows = size;
}

void h5_out_row(h5_out* h, int g, const double* row) {
  if (g < 0 || g >= h->ngroup) return;
  h5_group* gr = &h->group[g];
  double* buf = gr->buf[gr->slot];
  memcpy(buf + (size_t)gr->nbuf[gr->slot] * (size_t)gr->ncol, row, sizeof(double) * (size_t)gr->ncol);
  if (++gr->nbuf[gr->slot] == H5_CHUNK) {
    out_thread_submit(gr->thread);
    gr->slot = out_thread_slot(gr->thread, 0);
    gr->nbuf[gr->slot] = 0;
  }
}

// every block of g written, and its thread joined
static void group_finish(h5_group* g) {
  if (g->nbuf[g->slot] > 0) {
    out_thread_submit(g->thread);
    g->slot = out_thread_slot(g->thread, 0);
    g->nbuf[g->slot] = 0;
  }
  out_thread_join(g->thread);
}

void h5_out_attr(h5_out* h, const char* key, const char* value) {
  h5_quiet q = h5_enter();
  attr_str(h->file, key, value ? value : "");
  h5_leave(q);
}

void h5_out_attr_num(h5_out* h, const char* key, double value) {
  h5_quiet q = h5_enter();
  hid_t sp = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(h->file, key, H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT);
  if (a >= 0) {
    H5Awrite(a, H5T_NATIVE_DOUBLE, &value);
    H5Aclose(a);
  }
  H5Sclose(sp);
  h5_leave(q);
}

// the groups' threads joined (an aborted run's blocks still being written first), and
// every object closed
static int close_all(h5_out* h) {
  int bad = h->failed;
  for (int k = 0; k < h->ngroup; k++) out_thread_join(h->group[k].thread);
  h5_quiet q = h5_enter();
  for (int k = 0; k < h->ngroup; k++) {
    h5_group* g = &h->group[k];
    bad |= g->failed;
    for (int c = 0; c < g->ncol; c++)
      if (g->ds[c] >= 0 && H5Dclose(g->ds[c]) < 0) bad = 1;
    if (g->grp >= 0 && H5Gclose(g->grp) < 0) bad = 1;
    out_thread_free(g->thread);
    free(g->ds);
    for (int s = 0; s < H5_NSLOT; s++) free(g->buf[s]);
    free(g->cols);
  }
  if (H5Fclose(h->file) < 0) bad = 1;
  h5_leave(q);
  return bad;
}

int h5_out_close(h5_out* h, diag* err) {
  if (!h) return 0;
  for (int k = 0; k < h->ngroup; k++) group_finish(&h->group[k]);
  int bad = close_all(h);
  if (bad) diag_set(err, h->path, 0, "write failed (HDF5)");
  free(h->path);
  free(h);
  return bad ? -1 : 0;
}

void h5_out_free(h5_out* h) {
  if (!h) return;
  close_all(h);
  free(h->path);
  free(h);
}
