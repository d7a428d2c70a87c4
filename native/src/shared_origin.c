/* SPDX-License-Identifier: GPL-3.0-or-later
 * SPDX-FileCopyrightText: 2026 CG Geometry developers
 *
 * shared_origin.c: the nearest hits of many rays from one origin (camera rays) by
 * projecting the spheres onto the rays' directions instead of tracing a tree.
 *
 * Every ray's direction d is mapped to plane coordinates X = (d . u) / (d . w),
 * Y = (d . v) / (d . w) of an orthonormal frame (u, v, w), w near the rays' mean
 * direction, and the rays are sorted into a grid of cells over the (X, Y) rectangle
 * they span, about one ray a cell, in tiles of TILE x TILE cells (each tile's rays
 * contiguous). The 4-wide tree gives the spheres of the leaves whose boxes meet the
 * rays' cone (four planes through the origin), and each of them in front of the
 * origin is then given the cells its
 * projection can touch: if a ray's line (both ways) passes within R of the centre C,
 * so does its projection onto the (u, w) plane within R of C's projection, which bounds
 * X by the two tangents from the origin to that circle (a quadratic in X), and the
 * same holds for Y with (v, w). R is the radius inflated beyond the cull of
 * sphere_pair.h (cg_may_hit_bound, which passes every pair the exact kernel can
 * report: R^2 = r^2 (1 + 1e-9) + 1e-9 |C - o|^2, ten times the cull's margin), so
 * every ray the cull lets through falls in the sphere's cells, with rounding of the
 * frame, the ray's X and the bounds far inside that margin. A tile then runs, for each
 * sphere listed in it and each ray of the sphere's cells, the cull and the exact pair
 * test of the BVH's packets (cg_pair_hit_t_offset, from the same shared-origin terms)
 * and merges with cg_merge_hit: the nearest t, the lower index on a tie, whatever the
 * order of the work. So the hits are the brute force's, bit for bit.
 *
 * A sphere that is not clearly in front of the origin and whose inflated cone of
 * directions can still reach the rays' cone, or that holds the origin, is tested
 * against every ray; when there are many such spheres, or the rays do not suit a
 * plane (a direction more than about 87 degrees from w), or some t_min is negative or
 * NaN (hits behind the origin would count), the caller traces the tree instead.
 *
 * Parallel rays (cg_parallel_occluded: a sun's shadow rays, one direction d from many
 * origins, any hit) are the same idea along d: with w = d / |d|, a ray's plane
 * coordinates are X = o . u, Y = o . v of its origin, and its line passes within R of a
 * centre C only if (C . u, C . v) is within R of (X, Y). R inflates the radius as above
 * with |C - o| at its largest (|o| + |C| over every origin and the root's boxes):
 * R^2 = r^2 (1 + 1e-9) + 1e-9 (|o| + |C|)^2, against the cull's 1e-10 and the
 * rounding of the plane coordinates (a few ulps of |o| and |C|). The spheres come from
 * the leaves whose boxes, grown by that inflation, meet the origins' rectangle extruded
 * along d; each is listed in the cells of its disc's bounding box, unless a summed-area
 * table of the rays over the cells says none of them holds a ray. A tile tests each
 * listed sphere against the rays of its cells that are not yet occluded: a sphere
 * wholly behind the ray's origin along d (beyond its radius and a margin far above the
 * roots' rounding; only where t_min >= 0), or whose disc misses the ray's (X, Y), is
 * skipped, then the cull and cg_pair_hit_t, and a ray is done at its first hit. The
 * answer is a boolean, so the order of the work does not matter, and every pair the
 * exact kernel can report is tested: the bytes of cg_bvh_occluded. A negative t_min
 * needs nothing special (the lines are taken both ways).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bvh.h"
#include "parallel.h"
#include "sphere_pair.h"

#define TILE 32 /* cells per tile side */
#define MAX_GLOBAL 64 /* spheres tested against every ray, at most */
#define MIN_COSINE 0.05 /* every ray within acos(0.05), about 87 degrees, of w */
#define SPHERE_BLOCK 16384
#define TILE_RAYS (4 * TILE * TILE) /* room for a tile's rays (more go in chunks) */

typedef struct {
    double u[3], v[3], w[3];
} plane_frame;

static double dot3(const double *a, const double *b) {
    return (a[0] * b[0] + a[1] * b[1]) + a[2] * b[2];
}

/* A unit vector orthogonal to unit w: w x (the axis w is least along), normalised. */
static void orthogonal(const double *w, double *u) {
    int k = fabs(w[0]) <= fabs(w[1]) && fabs(w[0]) <= fabs(w[2]) ? 0 : fabs(w[1]) <= fabs(w[2]) ? 1 : 2;
    double e[3] = {0.0, 0.0, 0.0};
    e[k] = 1.0;
    double c[3] = {w[1] * e[2] - w[2] * e[1], w[2] * e[0] - w[0] * e[2], w[0] * e[1] - w[1] * e[0]};
    double length = sqrt(dot3(c, c));
    for (int i = 0; i < 3; ++i) u[i] = c[i] / length;
}

/* The frame (u, v, w) of unit w. */
static void make_frame(const double *w, plane_frame *frame) {
    memcpy(frame->w, w, sizeof frame->w);
    orthogonal(frame->w, frame->u);
    const double *a = frame->w, *b = frame->u;
    double v[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    memcpy(frame->v, v, sizeof v);
}

/* One sphere's cells: [x0, x1] x [y0, y1]; x0 > x1 when no ray can meet it. */
typedef struct {
    int32_t x0, x1, y0, y1;
} cell_box;

#define GLOBAL_MARK INT32_MIN /* x0 of a sphere tested against every ray */

typedef struct {
    const cg_bvh *bvh;
    const double *o;
    plane_frame frame;
    double x_low, y_low, x_scale, y_scale; /* cell = floor((X - low) * scale) */
    double x_high, y_high;                 /* the rays' largest X and Y */
    int64_t columns, rows;                 /* cells */
    double min_cosine;                     /* of the rays' angle to w, less a margin */
    const int32_t *spheres;                /* the spheres in the rays' frustum (BVH order) */
    int64_t sphere_count;
    cell_box *boxes;                       /* per sphere of `spheres` */
    int64_t tiles_x, tiles;
    int64_t *counts; /* per sphere block and tile: entries (then their first index) */
    int64_t blocks;
    int64_t *globals_in_block;
    int parallel; /* parallel rays (cg_parallel_occluded): cells of the origins' X, Y */
    double spread2; /* parallel: 1e-9 (the largest |C - o|)^2 */
    int64_t *table; /* parallel: rays in cells [0, x) x [0, y) at x + (columns + 1) y */
} projection;

/* The cell of plane coordinate value x (low, scale of its axis) among n, clamped. */
static int32_t cell_of(double x, double low, double scale, int64_t n) {
    double at = floor((x - low) * scale);
    if (!(at >= 0.0)) return 0; /* below, or NaN (never for finite input) */
    return at >= (double)(n - 1) ? (int32_t)(n - 1) : (int32_t)at;
}

/* The plane-coordinate range [low, high] of directions whose line passes within sqrt(r2)
 * of the point (a, w) of a plane, w^2 > r2 (the tangents from the origin), widened by
 * the margin for rounding. */
static void tangent_range(double a, double w, double r2, double *low, double *high) {
    double den = w * w - r2;
    double root = sqrt(r2 * (a * a + den));
    double x_low = (a * w - root) / den, x_high = (a * w + root) / den;
    double margin = 1e-9 * ((1.0 + fabs(x_low)) + fabs(x_high));
    *low = x_low - margin;
    *high = x_high + margin;
}

/* Whether no direction whose line passes within radius = sqrt(r2) of the point (a, w)
 * (w^2 > r2) has a plane coordinate in [first, last]: tangent_range's roots are within
 * radius (|a| + w) / den of a w / den, a bound without roots or divisions (and a slack
 * far beyond their rounding). */
static int beyond(double a, double w, double r2, double radius, double first, double last) {
    double den = w * w - r2, centre = a * w, spread = radius * (fabs(a) + w);
    double slack = 1e-6 * ((fabs(centre) + spread) + den * fmax(fabs(first), fabs(last)));
    return centre + spread + slack < first * den || centre - spread - slack > last * den;
}

/* A sphere's disc for parallel rays: its centre's plane coordinates X, Y, its depth
 * C . w and the square of its inflated radius R (see the module). */
static void parallel_disc(const projection *p, const cg_sphere *sphere, double *disc) {
    double r = sphere->radius;
    disc[0] = dot3(sphere->center, p->frame.u);
    disc[1] = dot3(sphere->center, p->frame.v);
    disc[2] = dot3(sphere->center, p->frame.w);
    disc[3] = r * r * (1.0 + 1e-9) + p->spread2;
}

/* The cells of sphere s for parallel rays: its centre's plane coordinates within R,
 * the radius inflated as for rays from one origin with |C - o| at its largest (see the
 * module); a sphere that is not finite is tested against every ray. */
static cell_box parallel_cells(const projection *p, int64_t s) {
    cell_box none = {1, 0, 1, 0}, every = {GLOBAL_MARK, 0, 0, 0};
    double disc[4];
    parallel_disc(p, &p->bvh->spheres[s], disc);
    double x = disc[0], y = disc[1], radius = sqrt(disc[3]);
    if (!isfinite(x) || !isfinite(y) || !isfinite(radius)) return every;
    if (x + radius < p->x_low || x - radius > p->x_high || y + radius < p->y_low ||
        y - radius > p->y_high)
        return none;
    cell_box box = {cell_of(x - radius, p->x_low, p->x_scale, p->columns),
                    cell_of(x + radius, p->x_low, p->x_scale, p->columns),
                    cell_of(y - radius, p->y_low, p->y_scale, p->rows),
                    cell_of(y + radius, p->y_low, p->y_scale, p->rows)};
    const int64_t *t = p->table, row = p->columns + 1;
    int64_t rays = (t[(box.y1 + 1) * row + box.x1 + 1] - t[box.y0 * row + box.x1 + 1]) -
                   (t[(box.y1 + 1) * row + box.x0] - t[box.y0 * row + box.x0]);
    return rays > 0 ? box : none; /* no ray in its cells: listed nowhere */
}

/* The cells of sphere s (see the module). */
static cell_box sphere_cells(const projection *p, int64_t s) {
    if (p->parallel) return parallel_cells(p, s);
    const cg_sphere *sphere = &p->bvh->spheres[s];
    cell_box none = {1, 0, 1, 0}, every = {GLOBAL_MARK, 0, 0, 0};
    double f[3] = {sphere->center[0] - p->o[0], sphere->center[1] - p->o[1],
                   sphere->center[2] - p->o[2]};
    double d2 = dot3(f, f), r = sphere->radius;
    double r2 = r * r * (1.0 + 1e-9) + 1e-9 * d2;
    if (!isfinite(d2) || !isfinite(r2) || !(d2 > 1.0001 * r2)) return every;
    double cu = dot3(f, p->frame.u), cv = dot3(f, p->frame.v), cw = dot3(f, p->frame.w);
    if (cw > 0.0 && cw * cw - r2 >= 1e-3 * (cw * cw)) {
        double radius = sqrt(r2);
        if (p->y_scale > 0.0 && beyond(cv, cw, r2, radius, p->y_low, p->y_high)) return none;
        if (p->x_scale > 0.0 && beyond(cu, cw, r2, radius, p->x_low, p->x_high)) return none;
        double x_low, x_high, y_low, y_high;
        tangent_range(cv, cw, r2, &y_low, &y_high);
        if (p->y_scale > 0.0 && (y_high < p->y_low || y_low > p->y_high)) return none;
        tangent_range(cu, cw, r2, &x_low, &x_high);
        if (p->x_scale > 0.0 && (x_high < p->x_low || x_low > p->x_high)) return none;
        cell_box box = {cell_of(x_low, p->x_low, p->x_scale, p->columns),
                        cell_of(x_high, p->x_low, p->x_scale, p->columns),
                        cell_of(y_low, p->y_low, p->y_scale, p->rows),
                        cell_of(y_high, p->y_low, p->y_scale, p->rows)};
        return box;
    }
    /* not clearly in front: can its inflated cone reach the rays' cone? The angle
     * between f and w less the cone's half angle against the rays' largest angle. */
    double length = sqrt(d2);
    double cos_b = cw / length, sin_a = sqrt(r2 / d2);
    double sin_b = sqrt(fmax(0.0, 1.0 - cos_b * cos_b)), cos_a = sqrt(fmax(0.0, 1.0 - sin_a * sin_a));
    if (cos_b * cos_a + sin_b * sin_a < p->min_cosine - 1e-6) return none;
    return every;
}

/* The tiles a box spans: [tx0, tx1] x [ty0, ty1]. */
static void box_tiles(const cell_box *b, int64_t *tx0, int64_t *tx1, int64_t *ty0, int64_t *ty1) {
    *tx0 = b->x0 / TILE;
    *tx1 = b->x1 / TILE;
    *ty0 = b->y0 / TILE;
    *ty1 = b->y1 / TILE;
}

static void count_block(void *context, int64_t begin, int64_t end) {
    projection *p = context;
    int64_t block = begin / SPHERE_BLOCK, *counts = p->counts + block * p->tiles;
    int64_t globals = 0;
    for (int64_t s = begin; s < end; ++s) {
        cell_box box = sphere_cells(p, p->spheres[s]);
        p->boxes[s] = box;
        if (box.x0 == GLOBAL_MARK) {
            ++globals;
            continue;
        }
        if (box.x0 > box.x1 || box.y0 > box.y1) continue;
        int64_t tx0, tx1, ty0, ty1;
        box_tiles(&box, &tx0, &tx1, &ty0, &ty1);
        for (int64_t ty = ty0; ty <= ty1; ++ty)
            for (int64_t tx = tx0; tx <= tx1; ++tx) ++counts[ty * p->tiles_x + tx];
    }
    p->globals_in_block[block] = globals;
}

typedef struct {
    const projection *p;
    int32_t *entries; /* per tile, the spheres listed in it (indices of p->spheres) */
    int32_t *globals;
} fill_job;

static void fill_block(void *context, int64_t begin, int64_t end) {
    fill_job *job = context;
    const projection *p = job->p;
    int64_t block = begin / SPHERE_BLOCK, *next = p->counts + block * p->tiles;
    int64_t global = p->globals_in_block[block];
    for (int64_t s = begin; s < end; ++s) {
        const cell_box *box = &p->boxes[s];
        if (box->x0 == GLOBAL_MARK) {
            job->globals[global++] = p->spheres[s];
            continue;
        }
        if (box->x0 > box->x1 || box->y0 > box->y1) continue;
        int64_t tx0, tx1, ty0, ty1;
        box_tiles(box, &tx0, &tx1, &ty0, &ty1);
        for (int64_t ty = ty0; ty <= ty1; ++ty)
            for (int64_t tx = tx0; tx <= tx1; ++tx) job->entries[next[ty * p->tiles_x + tx]++] = (int32_t)s;
    }
}

/* The rays, sorted by cell (tiles first, then rows and columns of the tile's cells). */
typedef struct {
    const projection *p;
    const double *directions, *t_min, *t_max;
    int uniform;                /* t_min[0], t_max[0] bound every ray */
    const int32_t *order;       /* rays by cell */
    const int64_t *cell_start;  /* per cell in tile order, its first ray in order; +1 */
    const int64_t *tile_first;  /* per tile, its first entry */
    const int32_t *entries, *globals;
    int64_t global_count;
    double *t_out;
    int64_t *index_out;
} tile_job;

/* The cell's index in tile order. */
static int64_t cell_key(const projection *p, int64_t x, int64_t y) {
    int64_t tile = (y / TILE) * p->tiles_x + x / TILE;
    return tile * TILE * TILE + (y % TILE) * TILE + x % TILE;
}

typedef struct {
    double d[3], a, t_min, t_max, inverse_length, best_t;
    int64_t best_index;
} tile_ray;

/* A sphere's terms for rays from o (as cg_bvh_offsets makes them), its index and a
 * lower bound of the distance from o to any point a ray can hit on it. */
typedef struct {
    double f[3], c, bound, radius, near;
    int64_t index;
} sphere_terms;

static void make_terms(const cg_bvh *bvh, const double *o, int64_t s, double near,
                       sphere_terms *terms) {
    const cg_sphere *sphere = &bvh->spheres[s];
    terms->c = cg_offset_and_c(o, sphere->center, sphere->radius, terms->f);
    double bound = cg_cull_bound(terms->f, sphere->radius);
    terms->bound = isfinite(bound) ? bound : -INFINITY; /* culls nothing */
    terms->radius = sphere->radius;
    terms->near = near;
    terms->index = bvh->index[s];
}

/* A sphere against rays[first, last) of the tile. */
static void test_sphere(const sphere_terms *terms, tile_ray *rays, int64_t first, int64_t last) {
    for (int64_t i = first; i < last; ++i) {
        tile_ray *ray = &rays[i];
        double b = (terms->f[0] * ray->d[0] + terms->f[1] * ray->d[1]) + terms->f[2] * ray->d[2];
        if (b * b < ray->a * terms->bound) continue;
        if (ray->best_t < terms->near * ray->inverse_length) continue; /* every hit is farther */
        double t = cg_pair_hit_t_offset(terms->f, terms->c, ray->d, terms->radius, ray->t_min,
                                        ray->t_max);
        if (t < INFINITY) cg_merge_hit(t, terms->index, &ray->best_t, &ray->best_index);
    }
}

/* A lower bound of the distance from o to any point a ray can hit on sphere s, less a
 * margin for the kernel's rounding (0 when the inflated sphere is near o). */
static double near_distance(const cg_bvh *bvh, const double *o, int64_t s) {
    const cg_sphere *sphere = &bvh->spheres[s];
    double f[3] = {sphere->center[0] - o[0], sphere->center[1] - o[1], sphere->center[2] - o[2]};
    double length = sqrt(dot3(f, f));
    double near = (length - sphere->radius) - 1e-6 * (length + sphere->radius);
    return near > 0.0 ? near : 0.0;
}

/* Tiles [begin, end) with `capacity` rays of room: a tile's rays go in chunks that fit,
 * each chunk through every sphere listed in the tile. */
static void tile_rays(const tile_job *job, int64_t begin, int64_t end, tile_ray *rays,
                      int64_t capacity) {
    const projection *p = job->p;
    const cg_bvh *bvh = p->bvh;
    for (int64_t tile = begin; tile < end; ++tile) {
        const int64_t *starts = job->cell_start + tile * TILE * TILE;
        int64_t first = starts[0], count = starts[TILE * TILE] - first;
        int64_t tx = tile % p->tiles_x, ty = tile / p->tiles_x;
        for (int64_t chunk = 0; chunk < count; chunk += capacity) {
            int64_t size = count - chunk < capacity ? count - chunk : capacity;
            for (int64_t i = 0; i < size; ++i) {
                int64_t r = job->order[first + chunk + i];
                tile_ray *ray = &rays[i];
                memcpy(ray->d, job->directions + 3 * r, sizeof ray->d);
                ray->a = (ray->d[0] * ray->d[0] + ray->d[1] * ray->d[1]) + ray->d[2] * ray->d[2];
                ray->inverse_length = (1.0 - 1e-9) / sqrt(ray->a);
                ray->t_min = job->t_min[job->uniform ? 0 : r];
                ray->t_max = job->t_max[job->uniform ? 0 : r];
                ray->best_t = INFINITY;
                ray->best_index = -1;
            }
            int64_t low = first + chunk, high = low + size;
            for (int64_t e = job->tile_first[tile]; e < job->tile_first[tile + 1]; ++e) {
                int64_t k = job->entries[e], s = p->spheres[k];
                const cell_box *box = &p->boxes[k];
                int64_t x0 = box->x0 > tx * TILE ? box->x0 - tx * TILE : 0;
                int64_t x1 = box->x1 < tx * TILE + TILE - 1 ? box->x1 - tx * TILE : TILE - 1;
                int64_t y0 = box->y0 > ty * TILE ? box->y0 - ty * TILE : 0;
                int64_t y1 = box->y1 < ty * TILE + TILE - 1 ? box->y1 - ty * TILE : TILE - 1;
                sphere_terms terms;
                make_terms(bvh, p->o, s, near_distance(bvh, p->o, s), &terms);
                for (int64_t y = y0; y <= y1; ++y) {
                    int64_t from = starts[y * TILE + x0], to = starts[y * TILE + x1 + 1];
                    from = from > low ? from : low;
                    to = to < high ? to : high;
                    if (from < to) test_sphere(&terms, rays, from - low, to - low);
                }
            }
            for (int64_t g = 0; g < job->global_count; ++g) {
                sphere_terms terms;
                make_terms(bvh, p->o, job->globals[g], 0.0, &terms);
                test_sphere(&terms, rays, 0, size);
            }
            for (int64_t i = 0; i < size; ++i) {
                int64_t r = job->order[first + chunk + i];
                job->t_out[r] = rays[i].best_t;
                job->index_out[r] = rays[i].best_index;
            }
        }
    }
}

static void tile_block(void *context, int64_t begin, int64_t end) {
    tile_ray *rays = malloc(sizeof(tile_ray) * TILE_RAYS);
    if (!rays) { /* no memory for a tile's rays: one at a time (the same hits) */
        tile_ray one;
        tile_rays(context, begin, end, &one, 1);
        return;
    }
    tile_rays(context, begin, end, rays, TILE_RAYS);
    free(rays);
}

/* The rays' cone as four half-spaces n . (p - o) >= 0 through o (X >= x_low, X <= x_high,
 * the same in Y: together they also give d . w >= 0), widened by the margin of the
 * rays' rounding. */
typedef struct {
    double n[4][3];
    double offset[4]; /* parallel rays: the half-spaces n . p >= offset (o = 0) */
    double grow;      /* parallel rays: how far any sphere's disc reaches beyond its box */
} frustum;

static void rays_frustum(const projection *p, frustum *out) {
    memset(out, 0, sizeof *out);
    const double *u = p->frame.u, *v = p->frame.v, *w = p->frame.w;
    double x_margin = 1e-9 * ((1.0 + fabs(p->x_low)) + fabs(p->x_high));
    double y_margin = 1e-9 * ((1.0 + fabs(p->y_low)) + fabs(p->y_high));
    double x_low = p->x_low - x_margin, x_high = p->x_high + x_margin;
    double y_low = p->y_low - y_margin, y_high = p->y_high + y_margin;
    for (int k = 0; k < 3; ++k) {
        out->n[0][k] = u[k] - x_low * w[k];
        out->n[1][k] = x_high * w[k] - u[k];
        out->n[2][k] = v[k] - y_low * w[k];
        out->n[3][k] = y_high * w[k] - v[k];
    }
}

/* Whether a child box of a node (slot c) lies wholly outside one half-space, with every
 * sphere in it inflated as sphere_cells inflates it (by at most 3.2e-5 of its distance
 * from o: the box grown by 4e-5 of its centre's distance plus its half diagonal); for
 * parallel rays (f->grow > 0) the box grown by f->grow, plus 1e-9 of that reach. */
static int box_outside(const cg_node *node, int c, const double *o, const frustum *f) {
    double centre[3], half[3];
    for (int k = 0; k < 3; ++k) {
        double low = node->box[k][c], high = node->box[k + 3][c];
        centre[k] = 0.5 * (low + high) - o[k];
        half[k] = 0.5 * (high - low);
    }
    double reach = sqrt(dot3(centre, centre)) + sqrt(dot3(half, half));
    double grow = f->grow > 0.0 ? f->grow + 1e-9 * reach : 4e-5 * reach;
    for (int k = 0; k < 3; ++k) half[k] += grow;
    for (int plane = 0; plane < 4; ++plane) {
        const double *n = f->n[plane];
        double spread = (half[0] * fabs(n[0]) + half[1] * fabs(n[1])) + half[2] * fabs(n[2]);
        if (dot3(centre, n) + spread < f->offset[plane] - 1e-9 * reach) return 1;
    }
    return 0;
}

/* The spheres of every leaf whose box meets the frustum, in the tree's order (depth
 * first); returns how many. */
static int64_t frustum_spheres(const cg_bvh *bvh, const double *o, const frustum *f,
                               int32_t *out) {
    uint32_t stack[CG_STACK_MAX];
    int64_t top = 0, count = 0;
    stack[top++] = 0;
    while (top > 0) {
        const cg_node *node = &bvh->nodes[stack[--top]];
        for (int c = CG_BVH_WIDTH - 1; c >= 0; --c) {
            if (!(node->used >> c & 1) || box_outside(node, c, o, f)) continue;
            uint32_t child = node->child[c];
            if (!(child & CG_LEAF)) {
                stack[top++] = child;
                continue;
            }
            int64_t first = (child & ~CG_LEAF) >> 3, spheres = (child & 7) + 1;
            for (int64_t s = first; s < first + spheres; ++s) out[count++] = (int32_t)s;
        }
    }
    return count;
}

/* The grid of cells over the plane rectangle [x_low, x_high] x [y_low, y_high] of n
 * rays: about one ray a cell, the cells as square as the rectangle allows. */
static void plane_grid(projection *p, int64_t n, double x_low, double x_high, double y_low,
                       double y_high) {
    double width = x_high - x_low, height = y_high - y_low;
    double cells = (double)n;
    int64_t columns = 1, rows = 1;
    if (width > 0.0 && height > 0.0) {
        columns = (int64_t)ceil(sqrt(cells * width / height));
        rows = (int64_t)ceil(cells / (double)columns);
    } else if (width > 0.0) {
        columns = n;
    } else if (height > 0.0) {
        rows = n;
    }
    if (columns > (1 << 20)) columns = 1 << 20;
    if (rows > (1 << 20)) rows = 1 << 20;
    p->x_low = x_low;
    p->y_low = y_low;
    p->x_high = x_high;
    p->y_high = y_high;
    p->x_scale = width > 0.0 ? (double)columns / width * (1.0 - 1e-12) : 0.0;
    p->y_scale = height > 0.0 ? (double)rows / height * (1.0 - 1e-12) : 0.0;
    p->columns = columns;
    p->rows = rows;
}

/* The tiles of p's grid and the n rays at plane coordinates (xs, ys) sorted by cell (a
 * counting sort into order, keys: room for n); returns per cell in tile order its first
 * ray in order, +1 (to free), or NULL without memory. */
static int64_t *sort_rays(projection *p, int64_t n, const double *xs, const double *ys,
                          int64_t *keys, int32_t *order) {
    p->tiles_x = (p->columns + TILE - 1) / TILE;
    int64_t tiles_y = (p->rows + TILE - 1) / TILE;
    p->tiles = p->tiles_x * tiles_y;
    int64_t cell_count = p->tiles * TILE * TILE;
    int64_t *cell_start = calloc((size_t)cell_count + 1, sizeof(int64_t));
    int64_t *next = malloc(sizeof(int64_t) * (size_t)cell_count);
    if (!cell_start || !next) {
        free(cell_start);
        free(next);
        return NULL;
    }
    for (int64_t i = 0; i < n; ++i) {
        int64_t x = cell_of(xs[i], p->x_low, p->x_scale, p->columns);
        int64_t y = cell_of(ys[i], p->y_low, p->y_scale, p->rows);
        keys[i] = cell_key(p, x, y);
        ++cell_start[keys[i] + 1];
    }
    for (int64_t c = 0; c < cell_count; ++c) cell_start[c + 1] += cell_start[c];
    memcpy(next, cell_start, sizeof(int64_t) * (size_t)cell_count);
    for (int64_t i = 0; i < n; ++i) order[next[keys[i]]++] = (int32_t)i;
    free(next);
    return cell_start;
}

/* The spheres p->spheres[p->sphere_count] listed in the tiles their cells span (count,
 * then fill, SPHERE_BLOCK at a time on `threads`): *tile_first per tile its first entry,
 * +1, *entries the spheres (indices of p->spheres), *globals those tested against every
 * ray (*global_count of them); the caller frees all three and p's arrays. CG_OK,
 * CG_ERR_MEMORY, or CG_ERR_UNSUITED with more than max_global globals. */
static int32_t bin_spheres(projection *p, int64_t max_global, int32_t threads,
                           int64_t **tile_first, int32_t **entries, int32_t **globals,
                           int64_t *global_count) {
    int64_t m = p->sphere_count;
    p->blocks = (m + SPHERE_BLOCK - 1) / SPHERE_BLOCK;
    p->boxes = malloc(sizeof(cell_box) * (size_t)(m ? m : 1));
    p->counts = calloc((size_t)(p->blocks * p->tiles) + 1, sizeof(int64_t));
    p->globals_in_block = malloc(sizeof(int64_t) * (size_t)(p->blocks + 1));
    int64_t *first = *tile_first = malloc(sizeof(int64_t) * (size_t)(p->tiles + 1));
    if (!p->boxes || !p->counts || !p->globals_in_block || !first) return CG_ERR_MEMORY;
    cg_parallel_for(m, SPHERE_BLOCK, threads, count_block, p);
    int64_t total_globals = 0;
    for (int64_t b = 0; b < p->blocks; ++b) {
        int64_t count = p->globals_in_block[b];
        p->globals_in_block[b] = total_globals;
        total_globals += count;
    }
    *global_count = total_globals;
    if (total_globals > max_global) return CG_ERR_UNSUITED;
    int64_t total = 0;
    for (int64_t t = 0; t < p->tiles; ++t) {
        first[t] = total;
        for (int64_t b = 0; b < p->blocks; ++b) {
            int64_t count = p->counts[b * p->tiles + t];
            p->counts[b * p->tiles + t] = total;
            total += count;
        }
    }
    first[p->tiles] = total;
    *entries = malloc(sizeof(int32_t) * (size_t)(total ? total : 1));
    *globals = malloc(sizeof(int32_t) * (size_t)(total_globals ? total_globals : 1));
    if (!*entries || !*globals) return CG_ERR_MEMORY;
    fill_job fill = {p, *entries, *globals};
    cg_parallel_for(m, SPHERE_BLOCK, threads, fill_block, &fill);
    return CG_OK;
}

/* The working arrays of one projection, allocated and freed together: the rays' plane
 * coordinates (X in xs[0, n), Y in xs[n, 2n)), their cell order and keys, room for the
 * m spheres of the frustum, and what sort_rays and bin_spheres make. */
typedef struct {
    double *xs;
    int32_t *order;
    int64_t *keys;
    int32_t *spheres;
    int64_t *cell_start, *tile_first;
    int32_t *entries, *globals;
} projection_arrays;

/* The arrays sized for n rays and m spheres: 1, or 0 without memory (free them still). */
static int arrays_alloc(projection_arrays *a, int64_t n, int64_t m) {
    *a = (projection_arrays){
        .xs = malloc(sizeof(double) * 2 * (size_t)n),
        .order = malloc(sizeof(int32_t) * (size_t)n),
        .keys = malloc(sizeof(int64_t) * (size_t)n),
        .spheres = malloc(sizeof(int32_t) * (size_t)(m ? m : 1)),
    };
    return a->xs && a->order && a->keys && a->spheres;
}

/* Frees a's arrays and those bin_spheres (and the parallel rays' table) gave p. */
static void arrays_free(projection_arrays *a, projection *p) {
    free(a->xs);
    free(a->order);
    free(a->keys);
    free(a->spheres);
    free(a->cell_start);
    free(a->tile_first);
    free(a->entries);
    free(a->globals);
    free(p->boxes);
    free(p->counts);
    free(p->globals_in_block);
    free(p->table);
}

/* The rays' frame and plane rectangle; 0 when they do not suit a plane. */
static int ray_plane(int64_t n, const double *directions, const double *t_min, int uniform,
                     const double *frame_w, projection *p, double *xs, double *ys) {
    double w[3] = {0.0, 0.0, 0.0};
    if (frame_w) {
        memcpy(w, frame_w, sizeof w);
    } else {
        for (int64_t i = 0; i < n; ++i) {
            const double *d = directions + 3 * i;
            double length = sqrt(dot3(d, d));
            if (!(length > 0.0)) return 0;
            for (int k = 0; k < 3; ++k) w[k] += d[k] / length;
        }
    }
    double length = sqrt(dot3(w, w));
    if (!(length > 0.0) || !isfinite(length)) return 0;
    for (int k = 0; k < 3; ++k) w[k] = w[k] / length;
    make_frame(w, &p->frame);
    double x_low = INFINITY, x_high = -INFINITY, y_low = INFINITY, y_high = -INFINITY;
    double min_cosine = 1.0;
    for (int64_t i = 0; i < n; ++i) {
        const double *d = directions + 3 * i;
        if (!(t_min[uniform ? 0 : i] >= 0.0)) return 0;
        double s = dot3(d, p->frame.w), dd = dot3(d, d);
        if (!(s > 0.0 && s * s >= MIN_COSINE * MIN_COSINE * dd)) return 0;
        double x = dot3(d, p->frame.u) / s, y = dot3(d, p->frame.v) / s;
        xs[i] = x;
        ys[i] = y;
        x_low = fmin(x_low, x);
        x_high = fmax(x_high, x);
        y_low = fmin(y_low, y);
        y_high = fmax(y_high, y);
        double cosine = s / sqrt(dd);
        min_cosine = fmin(min_cosine, cosine);
    }
    if (!isfinite(x_low) || !isfinite(x_high) || !isfinite(y_low) || !isfinite(y_high)) return 0;
    plane_grid(p, n, x_low, x_high, y_low, y_high);
    p->min_cosine = min_cosine;
    return 1;
}

int32_t cg_shared_origin_nearest(const cg_bvh *bvh, int64_t n, const double *o,
                                 const double *directions, const double *t_min,
                                 const double *t_max, int uniform, const double *frame_w,
                                 double *t_out, int64_t *index_out, int32_t threads) {
    if (n < 1 || n > INT32_MAX) return CG_ERR_UNSUITED;
    projection p = {.bvh = bvh, .o = o};
    projection_arrays work;
    int32_t status = CG_ERR_MEMORY;
    if (!arrays_alloc(&work, n, bvh->sphere_count)) goto done;
    if (!ray_plane(n, directions, t_min, uniform, frame_w, &p, work.xs, work.xs + n)) {
        status = CG_ERR_UNSUITED;
        goto done;
    }
    work.cell_start = sort_rays(&p, n, work.xs, work.xs + n, work.keys, work.order);
    if (!work.cell_start) goto done;
    /* the spheres in the rays' frustum, their cells counted per block and tile, then
     * listed */
    frustum cone;
    rays_frustum(&p, &cone);
    p.sphere_count = frustum_spheres(bvh, o, &cone, work.spheres);
    p.spheres = work.spheres;
    int64_t global_count;
    status = bin_spheres(&p, MAX_GLOBAL, threads, &work.tile_first, &work.entries, &work.globals,
                         &global_count);
    if (status != CG_OK) goto done;
    tile_job job = {.p = &p,
                    .directions = directions,
                    .t_min = t_min,
                    .t_max = t_max,
                    .uniform = uniform,
                    .order = work.order,
                    .cell_start = work.cell_start,
                    .tile_first = work.tile_first,
                    .entries = work.entries,
                    .globals = work.globals,
                    .global_count = global_count,
                    .t_out = t_out,
                    .index_out = index_out};
    cg_parallel_for(p.tiles, 8, threads, tile_block, &job);
    status = CG_OK;
done:
    arrays_free(&work, &p);
    return status;
}

int32_t cg_bvh_nearest_projected(const cg_bvh *bvh, int64_t n, const double *o,
                                 const double *directions, const double *t_min,
                                 const double *t_max, double *t_out, int64_t *index_out,
                                 int32_t threads) {
    if (!bvh) return CG_ERR_NULL;
    if (n < 0 || n > INT64_MAX / 3) return CG_ERR_SIZE;
    if (n == 0) return CG_OK;
    if (!o || !directions || !t_min || !t_max || !t_out || !index_out) return CG_ERR_NULL;
    return cg_shared_origin_nearest(bvh, n, o, directions, t_min, t_max, 0, NULL, t_out,
                                    index_out, threads);
}

/* --- parallel rays: any hit of rays of one direction from many origins --------------- */

#define MAX_PARALLEL_GLOBAL 16 /* spheres that are not finite, at most */

/* A ray of a parallel tile: its origin, plane depth (o . w, -inf when t_min < 0) and
 * interval; done once it hits. */
typedef struct {
    double o[3], x, y, depth, t_min, t_max;
    int done;
} parallel_ray;

typedef struct {
    const projection *p;
    const double *origins, *d, *t_min, *t_max;
    double a, behind_margin; /* |d|^2; the slack of a sphere behind a ray (see below) */
    const int32_t *order;
    const int64_t *cell_start, *tile_first;
    const int32_t *entries, *globals;
    int64_t global_count;
    uint8_t *occluded_out;
} parallel_job;

/* Sphere s against rays[first, last) that are not done: a sphere wholly behind a ray
 * (its centre's depth cw more than radius + margin below the ray's: every point of it
 * is at t < 0, the kernel's roots' rounding included) is skipped, then the cull and
 * cg_pair_hit_t. */
static void parallel_sphere(const parallel_job *job, const cg_sphere *sphere,
                            const double *disc, parallel_ray *rays, int64_t first, int64_t last) {
    const double *d = job->d, *c = sphere->center;
    double r = sphere->radius, behind = r * (1.0 + 1e-6) + job->behind_margin;
    double x = disc[0], y = disc[1], cw = disc[2], r2 = disc[3];
    for (int64_t i = first; i < last; ++i) {
        parallel_ray *ray = &rays[i];
        if (ray->done || ray->depth - cw > behind) continue;
        double dx = ray->x - x, dy = ray->y - y;
        if (dx * dx + dy * dy > r2) continue;
        double f[3] = {ray->o[0] - c[0], ray->o[1] - c[1], ray->o[2] - c[2]};
        if (!cg_may_hit(f, d, job->a, r)) continue;
        ray->done = cg_pair_hit_t(ray->o, d, c, r, ray->t_min, ray->t_max) < INFINITY;
    }
}

static void parallel_tiles(void *context, int64_t begin, int64_t end) {
    const parallel_job *job = context;
    const projection *p = job->p;
    const cg_bvh *bvh = p->bvh;
    parallel_ray *rays = malloc(sizeof(parallel_ray) * TILE_RAYS);
    parallel_ray one;
    int64_t capacity = rays ? TILE_RAYS : 1; /* no memory: one ray at a time */
    if (!rays) rays = &one;
    for (int64_t tile = begin; tile < end; ++tile) {
        const int64_t *starts = job->cell_start + tile * TILE * TILE;
        int64_t first = starts[0], count = starts[TILE * TILE] - first;
        int64_t tx = tile % p->tiles_x, ty = tile / p->tiles_x;
        for (int64_t chunk = 0; chunk < count; chunk += capacity) {
            int64_t size = count - chunk < capacity ? count - chunk : capacity;
            for (int64_t i = 0; i < size; ++i) {
                int64_t r = job->order[first + chunk + i];
                parallel_ray *ray = &rays[i];
                memcpy(ray->o, job->origins + 3 * r, sizeof ray->o);
                ray->x = dot3(ray->o, p->frame.u);
                ray->y = dot3(ray->o, p->frame.v);
                ray->t_min = job->t_min[r];
                ray->t_max = job->t_max[r];
                ray->depth = ray->t_min >= 0.0 ? dot3(ray->o, p->frame.w) : -INFINITY;
                ray->done = 0;
            }
            int64_t low = first + chunk, high = low + size;
            for (int64_t e = job->tile_first[tile]; e < job->tile_first[tile + 1]; ++e) {
                int64_t k = job->entries[e];
                const cg_sphere *sphere = &bvh->spheres[p->spheres[k]];
                double disc[4];
                parallel_disc(p, sphere, disc);
                const cell_box *box = &p->boxes[k];
                int64_t x0 = box->x0 > tx * TILE ? box->x0 - tx * TILE : 0;
                int64_t x1 = box->x1 < tx * TILE + TILE - 1 ? box->x1 - tx * TILE : TILE - 1;
                int64_t y0 = box->y0 > ty * TILE ? box->y0 - ty * TILE : 0;
                int64_t y1 = box->y1 < ty * TILE + TILE - 1 ? box->y1 - ty * TILE : TILE - 1;
                for (int64_t y = y0; y <= y1; ++y) {
                    int64_t from = starts[y * TILE + x0], to = starts[y * TILE + x1 + 1];
                    from = from > low ? from : low;
                    to = to < high ? to : high;
                    if (from < to) parallel_sphere(job, sphere, disc, rays, from - low, to - low);
                }
            }
            for (int64_t g = 0; g < job->global_count; ++g) {
                const cg_sphere *sphere = &bvh->spheres[job->globals[g]];
                double every[4] = {0.0, 0.0, -INFINITY, INFINITY}; /* never behind or beside */
                parallel_sphere(job, sphere, every, rays, 0, size);
            }
            for (int64_t i = 0; i < size; ++i)
                job->occluded_out[job->order[first + chunk + i]] = (uint8_t)rays[i].done;
        }
    }
    if (rays != &one) free(rays);
}

int32_t cg_parallel_occluded(const cg_bvh *bvh, int64_t n, const double *origins,
                             const double *d, const double *t_min, const double *t_max,
                             uint8_t *occluded_out, int32_t threads) {
    if (n < 1 || n > INT32_MAX || bvh->sphere_count < 1) return CG_ERR_UNSUITED;
    double a = dot3(d, d), length = sqrt(a);
    if (!(length > 0.0) || !isfinite(length)) return CG_ERR_UNSUITED;
    projection p = {.bvh = bvh, .parallel = 1};
    double w[3] = {d[0] / length, d[1] / length, d[2] / length};
    make_frame(w, &p.frame);
    projection_arrays work;
    int32_t status = CG_ERR_MEMORY;
    if (!arrays_alloc(&work, n, bvh->sphere_count)) goto done;
    /* the origins' plane coordinates and rectangle, and the largest |o| and |C| */
    double x_low = INFINITY, x_high = -INFINITY, y_low = INFINITY, y_high = -INFINITY;
    double reach_o = 0.0, reach_c = 0.0;
    for (int64_t i = 0; i < n; ++i) {
        const double *o = origins + 3 * i;
        double x = dot3(o, p.frame.u), y = dot3(o, p.frame.v);
        work.xs[i] = x;
        work.xs[n + i] = y;
        x_low = fmin(x_low, x);
        x_high = fmax(x_high, x);
        y_low = fmin(y_low, y);
        y_high = fmax(y_high, y);
        reach_o = fmax(reach_o, dot3(o, o));
        if (!isfinite(x) || !isfinite(y) || !isfinite(dot3(o, o))) {
            status = CG_ERR_UNSUITED;
            goto done;
        }
    }
    /* |C| <= the largest corner of the root's boxes (which hold every sphere) */
    const cg_node *root = &bvh->nodes[0];
    double corner[3] = {0.0, 0.0, 0.0};
    for (int c = 0; c < CG_BVH_WIDTH; ++c)
        if (root->used >> c & 1)
            for (int k = 0; k < 3; ++k)
                corner[k] = fmax(corner[k], fmax(fabs(root->box[k][c]), fabs(root->box[k + 3][c])));
    reach_c = dot3(corner, corner);
    double reach = (sqrt(reach_o) + sqrt(reach_c)) * (1.0 + 1e-6);
    if (!isfinite(reach)) {
        status = CG_ERR_UNSUITED;
        goto done;
    }
    p.spread2 = 1e-9 * (reach * reach);
    plane_grid(&p, n, x_low, x_high, y_low, y_high);
    work.cell_start = sort_rays(&p, n, work.xs, work.xs + n, work.keys, work.order);
    if (!work.cell_start) goto done;
    /* the rays' summed-area table over the cells */
    int64_t row = p.columns + 1;
    p.table = calloc((size_t)(row * (p.rows + 1)), sizeof(int64_t));
    if (!p.table) goto done;
    for (int64_t y = 0; y < p.rows; ++y)
        for (int64_t x = 0, line = 0; x < p.columns; ++x) {
            int64_t key = cell_key(&p, x, y);
            line += work.cell_start[key + 1] - work.cell_start[key];
            p.table[(y + 1) * row + x + 1] = p.table[y * row + x + 1] + line;
        }
    /* the spheres of the leaves whose boxes, grown by the discs' inflation, meet the
     * origins' rectangle extruded along d: X >= x_low, X <= x_high, the same in Y */
    frustum prism = {.grow = sqrt(p.spread2) * (1.0 + 1e-6)};
    for (int k = 0; k < 3; ++k) {
        prism.n[0][k] = p.frame.u[k];
        prism.n[1][k] = -p.frame.u[k];
        prism.n[2][k] = p.frame.v[k];
        prism.n[3][k] = -p.frame.v[k];
    }
    double x_margin = 1e-9 * (fabs(x_low) + fabs(x_high));
    double y_margin = 1e-9 * (fabs(y_low) + fabs(y_high));
    prism.offset[0] = x_low - x_margin;
    prism.offset[1] = -x_high - x_margin;
    prism.offset[2] = y_low - y_margin;
    prism.offset[3] = -y_high - y_margin;
    double zero[3] = {0.0, 0.0, 0.0};
    p.sphere_count = frustum_spheres(bvh, zero, &prism, work.spheres);
    p.spheres = work.spheres;
    int64_t global_count;
    status = bin_spheres(&p, MAX_PARALLEL_GLOBAL, threads, &work.tile_first, &work.entries,
                         &work.globals, &global_count);
    if (status != CG_OK) goto done;
    parallel_job job = {.p = &p,
                        .origins = origins,
                        .d = d,
                        .t_min = t_min,
                        .t_max = t_max,
                        .a = a,
                        .behind_margin = 1e-6 * reach,
                        .order = work.order,
                        .cell_start = work.cell_start,
                        .tile_first = work.tile_first,
                        .entries = work.entries,
                        .globals = work.globals,
                        .global_count = global_count,
                        .occluded_out = occluded_out};
    cg_parallel_for(p.tiles, 8, threads, parallel_tiles, &job);
    status = CG_OK;
done:
    arrays_free(&work, &p);
    return status;
}

int32_t cg_bvh_occluded_parallel(const cg_bvh *bvh, int64_t n, const double *origins,
                                 const double *d, const double *t_min, const double *t_max,
                                 uint8_t *occluded_out, int32_t threads) {
    if (!bvh) return CG_ERR_NULL;
    if (n < 0 || n > INT64_MAX / 3) return CG_ERR_SIZE;
    if (n == 0) return CG_OK;
    if (!origins || !d || !t_min || !t_max || !occluded_out) return CG_ERR_NULL;
    return cg_parallel_occluded(bvh, n, origins, d, t_min, t_max, occluded_out, threads);
}
