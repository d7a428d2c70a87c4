/* SPDX-License-Identifier: GPL-3.0-or-later
 * SPDX-FileCopyrightText: 2026 CG Geometry developers
 *
 * check_reference.c: run the library's entry points on reference inputs and compare
 * every output, bit for bit, with the results the numpy backend wrote.
 *
 * Built for another platform and run there (under qemu-user or wine on a Linux machine,
 * see tests/native/test_cross_platform.py), it shows that the cross-compiled library
 * computes the same bits as numpy on that platform.
 *
 *     check_reference FILE
 *
 * The kernels run on the instruction set the library picks for this CPU, or on the one
 * the environment variable CG_GEOMETRY_ISA names (baseline, avx2, avx512); the first
 * line printed is "isa: NAME", and an ISA the CPU cannot run is refused (exit status 3)
 * with the features it lacks.
 *
 * FILE (written by tests/native/reference.py, little-endian) is the magic "CGREF001"
 * followed by cases; a case is a u32 name length, the name, a u32 array count, then
 * arrays: a kind byte ('d' double, 'q' int64, 'b' uint8), 7 padding bytes, an int64
 * element count and the elements. The entry point named by the case reads the leading
 * arrays as inputs (the last one: int64 parameters such as the thread count); the
 * remaining arrays are the expected outputs.
 *
 * Prints one line per mismatch and a last line "N passed, M failed"; the exit status is
 * 0 only when every case ran and matched.
 */
#include "cg_geometry.h"

#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_ARRAYS 16

typedef struct {
    char kind;
    int64_t count;
    void *data;
} array;

#define D(i) ((const double *)in[i].data)
#define Q(i) ((const int64_t *)in[i].data)
#define OUT_D(i) ((double *)out[i].data)
#define OUT_Q(i) ((int64_t *)out[i].data)
#define OUT_B(i) ((uint8_t *)out[i].data)
/* Rays: origins, directions, t_min, t_max are inputs 0..3; the ray count is t_min's. */
#define RAYS in[2].count, D(0), D(1), D(2), D(3)
#define THREADS(i) ((int32_t)Q(i)[0])

static int32_t spheres_nearest_brute(const array *in, array *out) {
    return cg_spheres_nearest_brute(RAYS, in[5].count, D(4), D(5), OUT_D(0), OUT_Q(1),
                                    THREADS(6));
}

static int32_t spheres_occluded_brute(const array *in, array *out) {
    return cg_spheres_occluded_brute(RAYS, in[5].count, D(4), D(5), OUT_B(0), THREADS(6));
}

static int32_t spheres_hit_geometry(const array *in, array *out) {
    return cg_spheres_hit_geometry(in[2].count, D(0), D(1), D(2), Q(3), in[4].count / 3,
                                   D(4), OUT_D(0), OUT_D(1), THREADS(5));
}

static int32_t bvh_nearest(const array *in, array *out) {
    cg_bvh *bvh = cg_bvh_build(in[5].count, D(4), D(5));
    if (bvh == NULL) return CG_ERR_MEMORY;
    int32_t status = cg_bvh_nearest(bvh, RAYS, (int32_t)Q(6)[1], OUT_D(0), OUT_Q(1),
                                    THREADS(6));
    cg_bvh_free(bvh);
    return status;
}

static int32_t bvh_occluded(const array *in, array *out) {
    cg_bvh *bvh = cg_bvh_build(in[5].count, D(4), D(5));
    if (bvh == NULL) return CG_ERR_MEMORY;
    int32_t status = cg_bvh_occluded(bvh, RAYS, OUT_B(0), THREADS(6));
    cg_bvh_free(bvh);
    return status;
}

/* Every hit: the count pass, offsets from its counts (the expected offsets' array is
 * overwritten), then the fill pass. in[6] = {threads, max_hits, use a BVH}. */
static int32_t spheres_all_hits(const array *in, array *out) {
    int64_t n = in[2].count;
    cg_bvh *bvh = NULL;
    if (Q(6)[2]) {
        bvh = cg_bvh_build(in[5].count, D(4), D(5));
        if (bvh == NULL) return CG_ERR_MEMORY;
    }
    int64_t *counts = malloc(sizeof(int64_t) * (size_t)(n + 1));
    int32_t status = counts ? CG_OK : CG_ERR_MEMORY;
    if (status == CG_OK)
        status = cg_spheres_all_hits_count(bvh, RAYS, in[5].count, D(4), D(5), Q(6)[1], counts,
                                           THREADS(6));
    if (status == CG_OK && out[0].count != n + 1) status = CG_ERR_SIZE;
    if (status == CG_OK) {
        OUT_Q(0)[0] = 0;
        for (int64_t i = 0; i < n; i++) OUT_Q(0)[i + 1] = OUT_Q(0)[i] + counts[i];
        status = cg_spheres_all_hits_fill(bvh, RAYS, in[5].count, D(4), D(5), Q(6)[1], OUT_Q(0),
                                          out[1].count, OUT_D(1), OUT_Q(2), OUT_B(3), THREADS(6));
    }
    free(counts);
    cg_bvh_free(bvh);
    return status;
}

/* A render: in[0..6] = centers, radii, x, y, camera (12), clip (2), lights (8 per light),
 * in[7] = {threads, orthographic}; the image (derived from the light) is not compared. */
static int32_t render_spheres(const array *in, array *out) {
    int64_t pixels = in[2].count * in[3].count, lights = in[6].count / 8;
    cg_bvh *bvh = cg_bvh_build(in[1].count, D(0), D(1));
    float *image = malloc(sizeof(float) * 4 * (size_t)(pixels + 1));
    int32_t status = bvh && image ? CG_OK : CG_ERR_MEMORY;
    if (status == CG_OK)
        status = cg_render_spheres(bvh, in[1].count, D(0), in[2].count, in[3].count, D(2), D(3),
                                   D(4), (int32_t)Q(7)[1], D(5)[0], D(5)[1], 0, pixels, lights,
                                   D(6), OUT_D(0), OUT_Q(1), OUT_D(2), NULL,
                                   lights ? OUT_D(3) : NULL, lights ? image : NULL, NULL,
                                   THREADS(7));
    free(image);
    cg_bvh_free(bvh);
    return status;
}

static int32_t quadrics_nearest(const array *in, array *out) {
    return cg_quadrics_nearest(RAYS, in[4].count / CG_QUADRIC_DOUBLES, D(4), OUT_D(0),
                               OUT_Q(1), THREADS(5));
}

/* The inside counts (int32 in the library) as the int64 the reference holds. */
static void widen(const int32_t *inside, int64_t n, array *out) {
    for (int64_t i = 0; i < n; i++) OUT_Q(4)[i] = inside[i];
}

/* Point queries: in[0] = points, in[1], in[2] = centers, radii, in[3] = {threads}. */
static int32_t bvh_closest(const array *in, array *out) {
    int64_t n = in[0].count / 3;
    cg_bvh *bvh = cg_bvh_build(in[2].count, D(1), D(2));
    int32_t *inside = malloc(sizeof(int32_t) * (size_t)(n + 1));
    int32_t status = bvh && inside ? CG_OK : CG_ERR_MEMORY;
    if (status == CG_OK)
        status = cg_bvh_closest(bvh, n, D(0), OUT_D(0), OUT_D(1), OUT_D(2), OUT_Q(3), inside,
                                THREADS(3));
    if (status == CG_OK) widen(inside, n, out);
    free(inside);
    cg_bvh_free(bvh);
    return status;
}

/* in[0] = points, in[1] = frames (CG_ELLIPSOID_DOUBLES each), in[2] = {threads}. */
static int32_t ellipsoids_closest(const array *in, array *out) {
    int64_t n = in[0].count / 3;
    int32_t *inside = malloc(sizeof(int32_t) * (size_t)(n + 1));
    if (inside == NULL) return CG_ERR_MEMORY;
    int32_t status = cg_ellipsoids_closest(n, D(0), in[1].count / CG_ELLIPSOID_DOUBLES, D(1),
                                           OUT_D(0), OUT_D(1), OUT_D(2), OUT_Q(3), inside,
                                           THREADS(2));
    if (status == CG_OK) widen(inside, n, out);
    free(inside);
    return status;
}

typedef struct {
    const char *name;
    const char *inputs;  /* kinds of the input arrays */
    const char *outputs; /* kinds of the expected outputs */
    int32_t (*run)(const array *in, array *out);
} entry_point;

static const entry_point ENTRY_POINTS[] = {
    {"spheres_nearest_brute", "ddddddq", "dq", spheres_nearest_brute},
    {"spheres_occluded_brute", "ddddddq", "b", spheres_occluded_brute},
    {"spheres_hit_geometry", "dddqdq", "dd", spheres_hit_geometry},
    {"bvh_nearest", "ddddddq", "dq", bvh_nearest},
    {"bvh_occluded", "ddddddq", "b", bvh_occluded},
    {"quadrics_nearest", "dddddq", "dq", quadrics_nearest},
    {"spheres_all_hits", "ddddddq", "qdqb", spheres_all_hits},
    {"render_spheres", "dddddddq", "dqdd", render_spheres},
    {"bvh_closest", "dddq", "dddqq", bvh_closest},
    {"ellipsoids_closest", "ddq", "dddqq", ellipsoids_closest},
};

static size_t kind_size(char kind) {
    return kind == 'd' ? sizeof(double) : kind == 'q' ? sizeof(int64_t) : kind == 'b' ? 1 : 0;
}

static int read_exact(FILE *file, void *data, size_t size) {
    return size == 0 || fread(data, 1, size, file) == size;
}

/* Reads one array; 0 at a malformed or truncated one. */
static int read_array(FILE *file, array *a) {
    unsigned char head[8];
    if (!read_exact(file, head, 8) || !read_exact(file, &a->count, 8)) return 0;
    a->kind = (char)head[0];
    size_t size = kind_size(a->kind);
    if (size == 0 || a->count < 0 || a->count > (INT64_MAX / 16)) return 0;
    a->data = malloc((size_t)a->count * size + 1);
    return a->data != NULL && read_exact(file, a->data, (size_t)a->count * size);
}

static const entry_point *find_entry_point(const char *name) {
    for (size_t i = 0; i < sizeof ENTRY_POINTS / sizeof ENTRY_POINTS[0]; i++)
        if (strcmp(ENTRY_POINTS[i].name, name) == 0) return &ENTRY_POINTS[i];
    return NULL;
}

/* Compares got with expected element by element as bit patterns; reports the first
 * mismatch. Returns 1 when they are equal. */
static int same_bits(const char *name, int which, const array *expected, const array *got) {
    size_t size = kind_size(expected->kind);
    for (int64_t i = 0; i < expected->count; i++) {
        const unsigned char *e = (const unsigned char *)expected->data + (size_t)i * size;
        const unsigned char *g = (const unsigned char *)got->data + (size_t)i * size;
        if (memcmp(e, g, size) != 0) {
            uint64_t e_bits = 0, g_bits = 0;
            memcpy(&e_bits, e, size);
            memcpy(&g_bits, g, size);
            printf("MISMATCH %s output %d element %" PRId64 ": expected %016" PRIx64
                   " got %016" PRIx64 "\n",
                   name, which, i, e_bits, g_bits);
            return 0;
        }
    }
    return 1;
}

/* Runs one case; 1 when it matched, 0 when not, -1 when the file is malformed. */
static int run_case(FILE *file, uint32_t name_length) {
    char name[64] = {0};
    uint32_t count = 0;
    array arrays[MAX_ARRAYS] = {{0}}, outputs[MAX_ARRAYS] = {{0}};
    int result = -1;
    if (name_length >= sizeof name || !read_exact(file, name, name_length) ||
        !read_exact(file, &count, 4) || count > MAX_ARRAYS)
        return -1;
    uint32_t loaded = 0;
    while (loaded < count && read_array(file, &arrays[loaded])) loaded++;
    const entry_point *entry = find_entry_point(name);
    size_t n_in = entry ? strlen(entry->inputs) : 0, n_out = entry ? strlen(entry->outputs) : 0;
    if (loaded == count && entry != NULL && count == n_in + n_out) {
        result = 1;
        for (size_t i = 0; i < count; i++) {
            char kind = i < n_in ? entry->inputs[i] : entry->outputs[i - n_in];
            if (arrays[i].kind != kind) result = -1;
        }
        for (size_t i = 0; result == 1 && i < n_out; i++) {
            outputs[i] = arrays[n_in + i];
            outputs[i].data = calloc((size_t)outputs[i].count + 1, kind_size(outputs[i].kind));
            if (outputs[i].data == NULL) result = -1;
        }
        int32_t status = result == 1 ? entry->run(arrays, outputs) : CG_OK;
        if (status != CG_OK) {
            printf("FAILED %s: status %d\n", name, (int)status);
            result = 0;
        }
        for (size_t i = 0; result == 1 && i < n_out; i++)
            result = same_bits(name, (int)i, &arrays[n_in + i], &outputs[i]);
    } else {
        printf("MALFORMED case %s\n", name);
    }
    for (uint32_t i = 0; i < MAX_ARRAYS; i++) {
        free(arrays[i].data);
        free(outputs[i].data);
    }
    return result;
}

static const char *const ISA_NAMES[] = {"baseline", "avx2", "avx512"};

/* The ISA CG_GEOMETRY_ISA asks for, selected; 0, or 3 (with a message) when refused. */
static int select_isa(void) {
    const char *requested = getenv("CG_GEOMETRY_ISA");
    if (requested == NULL || *requested == '\0') return 0;
    for (int32_t isa = 0; isa < 3; ++isa) {
        if (strcmp(requested, ISA_NAMES[isa]) != 0) continue;
        if (cg_isa_select(isa) == CG_OK) return 0;
        int32_t features = cg_cpu_features();
        printf("refused: %s needs%s%s%s\n", requested,
               features & CG_CPU_AVX ? "" : " AVX", features & CG_CPU_AVX2 ? "" : " AVX2",
               isa == CG_ISA_AVX512 && !(features & CG_CPU_AVX512F) ? " AVX-512F" : "");
        return 3;
    }
    printf("refused: unknown instruction set %s\n", requested);
    return 3;
}

int main(int argc, char **argv) {
    if (argc != 2) {
        fprintf(stderr, "usage: %s REFERENCE_FILE\n", argv[0]);
        return 2;
    }
    int refused = select_isa();
    if (refused) return refused;
    printf("isa: %s\n", ISA_NAMES[cg_isa_active()]);
    FILE *file = fopen(argv[1], "rb");
    char magic[8];
    if (file == NULL || !read_exact(file, magic, 8) || memcmp(magic, "CGREF001", 8) != 0) {
        fprintf(stderr, "%s: not a reference file\n", argv[1]);
        return 2;
    }
    int passed = 0, failed = 0, malformed = 0;
    uint32_t name_length;
    while (!malformed && read_exact(file, &name_length, 4)) {
        int result = run_case(file, name_length);
        passed += result == 1;
        failed += result != 1;
        malformed = result < 0;
    }
    fclose(file);
    printf("%d passed, %d failed\n", passed, failed);
    return failed == 0 && passed > 0 ? 0 : 1;
}
