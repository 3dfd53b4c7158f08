/* dem/dem_internal.h: the internal state of the DEM engine, shared by the dem sources and by later
 * work built on the engine (assembly generation, measurement, void creation, snapshots).
 *
 * INVARIANTS
 * - Particles live in struct-of-arrays storage p.x[i], ... for index i in [0, n).
 *   The index of a particle changes: the arrays are PERMUTED (sorted by grid cell) at every
 *   neighbour rebuild and COMPACTED on deletion. Only the stable ID p.id[i] is permanent.
 *   idx[id] maps a stable ID to its current index (-1 once deleted); next_id IDs were issued.
 * - Pair list (pr.*): the Verlet half list of all pairs (i < j, by index) whose distance is
 *   below R_i + R_j + gs + skin at the last rebuild, ordered by i. pr.fs holds the shear
 *   force history; it is carried over rebuilds by the stable-ID pair key
 *   (dem_key(id_a, id_b), id_a < id_b), so permutations and deletions keep it.
 * - Bond list (bd.*): intact or just-broken parallel bonds; bd.i/bd.j are CURRENT indices,
 *   remapped whenever particles are permuted; broken bonds (bd.state == 0) are removed at
 *   the next rebuild. bd.pair is the pair-list entry of the same particle pair (-1 if none).
 * - Wall contacts (wc.*): particle-wall candidates at the last rebuild, ordered by particle
 *   index; history keyed by (ID, wall).
 * - Incidence: pairs pr_start[i]..pr_start[i+1]-1 have i as first particle (the list is
 *   ordered by i); inc_off[i]..inc_off[i+1]-1 in inc[] list, in increasing order, the pairs
 *   where i is the second particle. Bonds are kept sorted by first particle (dem_bond_csr):
 *   bstart[] and binc_off/binc likewise; wc_off for wall contacts. Forces are computed per pair into pr.f* and gathered per particle in this
 *   fixed order, so results are bitwise independent of the number of threads.
 * - One step (cycle.c step_once): rebuild if dirty; dem_forces (contact.c, one parallel
 *   loop over i: pairs with i first, then bonds with i first via pbond_law.h; the i-side
 *   sums go to p.fx/fy/mz, the j-side forces to pr.out/bd.out); wall contacts; serial break
 *   and annealing bookkeeping; update (gather of the j-side forces over inc/binc, body
 *   forces, local damping, leapfrog); walls move. Rebuild is triggered when a particle moved
 *   more than skin/2 since the last rebuild (x0, y0), or a wall did.
 * - Snapshots (snapshot.c) store these lists as they are and dem_relink rebuilds only the
 *   derived data, so a restart repeats the same rebuild schedule and summation order.
 * - Nothing is allocated per step: buffers grow geometrically at rebuilds only.
 * - `dirty` set means the next cycle must rebuild (particles added/removed/moved by the
 *   user, radii or materials changed, bonds added). */
#ifndef DOLINE_DEM_INTERNAL_H
#define DOLINE_DEM_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "doline/dem.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define DEM_BLOCK 1024 /* particles per block of the deterministic reductions */

/* Threads only pay for loops of some thousands of items (fork/join costs microseconds). */
#define DEM_PAR(n) ((n) >= s->par_min)

/* Particle loops are scheduled dynamically in chunks: on a shared machine a descheduled
 * thread's work is taken over instead of stalling the barrier. Which thread computes an
 * item never changes its result (per-item outputs, fixed-order sums). */
#define DEM_CHUNK 512

static inline uint64_t dem_key(int a, int b)
{
  return a < b ? ((uint64_t)(uint32_t)a << 32) | (uint32_t)b
               : ((uint64_t)(uint32_t)b << 32) | (uint32_t)a;
}

/* Mixed properties of a pair of materials (a contact or bond between materials a, b). */
typedef struct dem_mix {
  double emod, kn, inv_kratio, friction, damp_n, damp_s;
  double pb_emod, pb_inv_kratio, pb_ten, pb_coh, pb_tanphi, pb_mcf, pb_rmul;
  int anneal; /* both materials the same annealing material */
} dem_mix;

typedef struct dem_particles {
  int n, cap;
  int *id;
  int *mat;
  unsigned char *fix;
  double *x, *y, *th, *vx, *vy, *w;
  double *fx, *fy, *mz;          /* unbalanced force/moment of the last step (during a step:
                                  * the i-side sums of the force loops) */
  double *fsum;                  /* sum of |contact force| (solve ratio), during a step */
  double *r, *m, *inertia;       /* real mass and inertia */
  double *im, *iI;               /* inverse inertial mass / inertia (density scaling) */
  double *ex, *ey, *em;          /* applied external force / moment */
  double *x0, *y0;               /* positions at the last rebuild (skin check) */
  double *ktr, *krot;            /* stiffness sums at rebuild (time step) */
} dem_particles;

typedef struct dem_pairs {
  int n, cap;
  int *i, *j;
  int *mix;                       /* index into dem_sim.mix */
  unsigned char *bonded;          /* 1 if an intact bond joins the pair */
  unsigned char *anneal_req;      /* set by the force loop: contact wants a re-bond */
  double *fs;                     /* shear force history, N */
  double *kn, *cn, *cs;           /* normal stiffness N/m, dashpot coefficients N s/m (rebuild) */
  double *fn;                     /* last normal force (compression +), N */
  double *out;                    /* 3 per pair: force on j (x, y), moment on j */
} dem_pairs;

typedef struct dem_bonds {
  int n, cap;
  int *i, *j, *mix, *pair;
  unsigned char *state;           /* 1 intact, 0 broken (removed at the next rebuild) */
  unsigned char *brk;             /* break mode of this step (0 none); its stresses are
                                   * recomputed from fn, fs, mb, which keep the values at break */
  double *fn, *fs, *mb;           /* normal (tension +), shear force, moment on j */
  double *kbn;                    /* Eb / (R1 + R2), N/m^3, refreshed by dem_bond_csr */
  double *out;                    /* 3 per bond, as dem_pairs.out */
} dem_bonds;

typedef struct dem_wcontacts {
  int n, cap;
  int *i, *w;
  double *fs, *fn;
  double *ox, *oy, *om;           /* force and moment on the particle of this step */
} dem_wcontacts;

struct dem_sim {
  dem_particles p;
  int *idx;          /* stable ID -> index, -1 if deleted */
  int next_id, idx_cap;

  int nmat, mat_cap;
  dem_material *mat;
  dem_mix *mix;      /* nmat x nmat */

  int nwall, wall_cap;
  dem_wall *wall;
  double *wall_x0, *wall_y0;   /* wall start point at the last rebuild */
  double *wall_fx, *wall_fy;   /* force of the particles on each wall, last step */

  dem_pairs pr;
  dem_bonds bd;
  dem_wcontacts wc;
  int *inc_off, *inc;  int inc_cap, off_cap;  /* pairs where the particle is j */
  int *binc_off, *binc; int binc_cap;          /* bonds where the particle is j */
  int *bstart;          int bstart_cap;        /* bonds bstart[i]..bstart[i+1]-1 have i first */
  int *wc_off;

  /* cell grid */
  double gx0, gy0, cell;
  int gnx, gny;
  int *cell_start;  int cell_cap;
  int *perm, *iperm; int perm_cap;
  void *scratch;    size_t scratch_bytes;  /* scratch of the permutation, the bond merge and incidence (not held across calls) */
  void *hist;       size_t hist_bytes;     /* history transfer buffer */
  int *pr_start;    int pr_start_cap;      /* first pair of each particle as pair.i */

  /* parameters */
  double grav[2], alpha, dt_user, safety, gs, skin;
  int skin_set, density_scaling, nthreads, track_energy, par_min;
  void (*step_hook)(dem_sim *s, void *ctx); /* after every step of dem_cycle; NULL: none */
  void *step_hook_ctx;

  /* state */
  double time, dt;
  int64_t step;
  int dirty, rebuilds, bonds_dirty;
  double ratio;
  int want_ratio;
  double *blk;      /* per-block partial sums (ratio numerator, denominator, energies) */
  int blk_cap;
  double e_body, e_damp, e_wall, e_kin_sync;

  int nbreak, break_cap;      /* break records held (breaks[0] is break number break_first) */
  int break_first;            /* breaks numbered below it were forgotten (dem_breaks_forget) */
  dem_break *breaks;
  int any_break, any_anneal;
  int anneal_full_csr; /* tests: annealing redoes the bond lists in full (dem_bond_csr), the
                          reference of dem_bond_csr_appended's merge */
  int any_applied;  /* some particle has an applied force (dem_particle_apply) */

  /* blow-up check (cycle.c): limit f of dem_set_blowup_limit (0 = not set: the default,
   * < 0: off), smallest radius and the rebuild count it was taken at */
  double blowup_f, blowup_rmin;
  int blowup_rebuilds;
};

/* Contact normal stiffness (PFC5 linear): kn = A E* / L with A = 2 min(R1, R2) t,
 * L = R1 + R2, t = 1 m; or the constant Hookean kn of the materials. N/m. */
static inline double dem_pair_kn(const dem_mix *x, double ri, double rj)
{
  return x->kn > 0.0 ? x->kn : 2.0 * (ri < rj ? ri : rj) * x->emod / (ri + rj);
}

/* Ball-wall stiffness: A = 2 R t, L = R, so kn = 2 E_w t. N/m. */
static inline double dem_wall_kn(const dem_wall *w)
{
  return w->kn > 0.0 ? w->kn : 2.0 * w->emod;
}

/* Parallel-bond geometry and stiffness (Potyondy & Cundall 2004): Rb = lambda min(R1, R2),
 * Ab = 2 Rb t, Ib = 2 Rb^3 t / 3, kbn = Eb / (R1 + R2), kbs = kbn / kappa_b. */
typedef struct dem_bgeom {
  double rb, ab, ib, knA, ksA, knI;
  double inv_ab, rb_ib; /* 1 / Ab and Rb / Ib */
} dem_bgeom;

static inline dem_bgeom dem_bond_geom(const dem_mix *x, double ri, double rj)
{
  dem_bgeom g;
  g.rb = x->pb_rmul * (ri < rj ? ri : rj);
  g.ab = 2.0 * g.rb;
  g.ib = (2.0 / 3.0) * g.rb * g.rb * g.rb;
  const double irb = 1.0 / g.rb;
  g.inv_ab = 0.5 * irb;
  g.rb_ib = 1.5 * irb * irb;
  double kbn = x->pb_emod / (ri + rj);
  g.knA = kbn * g.ab;
  g.ksA = g.knA * x->pb_inv_kratio;
  g.knI = kbn * g.ib;
  return g;
}

/* Bond edge stresses (tension positive): st[0] = sigma = Fn/Ab + beta |M| Rb/Ib,
 * st[1] = tau = |Fs|/Ab, st[2] = shear strength c - (Fn/Ab) tan(phi). One function for the
 * failure test and the break record, so both see the same numbers. */
static inline void dem_bond_stress(const dem_mix *c, const dem_bgeom *g, double fn, double fs,
                                   double mb, double st[3])
{
  const double sn = fn * g->inv_ab;
  st[0] = sn + c->pb_mcf * (mb < 0.0 ? -mb : mb) * g->rb_ib;
  st[1] = (fs < 0.0 ? -fs : fs) * g->inv_ab;
  st[2] = c->pb_coh - sn * c->pb_tanphi;
}

/* sim.c */
int dem_grow(void **ptr, size_t elem, int *cap, int need);
int dem_particles_reserve(dem_sim *s, int need);
void dem_update_mass(dem_sim *s, int i);
int dem_mix_build(dem_sim *s);
/* neighbor.c */
int dem_rebuild(dem_sim *s);
int dem_compact(dem_sim *s, const unsigned char *del); /* remove particles with del[i] */
/* contact.c */
void dem_forces(dem_sim *s, int want_ratio); /* pairs and bonds */
void dem_wall_forces(dem_sim *s);
/* cycle.c: fn(s, ctx) runs after every step of dem_cycle (NULL: none), e.g. the rock tests'
 * wall servo (rocktest.c): a servo-controlled phase then cycles in chunks, and only the last
 * step of a chunk pays the solve ratio. fn must not add or remove particles, walls or bonds. */
void dem_set_step_hook(dem_sim *s, void (*fn)(dem_sim *s, void *ctx), void *ctx);
/* pbond.c */
int dem_bond_events(dem_sim *s);
int dem_bond_append(dem_sim *s, int i, int j, int pair);
/* Intact bonds per particle, by storage index: cnt[p.n] (dem/pbond.c). */
void dem_bond_counts_storage(const dem_sim *s, int *cnt);
int dem_bond_csr(dem_sim *s);
/* The same after bonds [nb0, n) were appended to lists dem_bond_csr left clean (neighbor.c). */
int dem_bond_csr_appended(dem_sim *s, int nb0);
/* cycle.c */
int dem_compute_dt(dem_sim *s);

#endif
