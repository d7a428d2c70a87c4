/* SPDX-License-Identifier: GPL-3.0-or-later
 * SPDX-FileCopyrightText: 2026 CG Geometry developers
 *
 * bvh8_build.c: the 8-wide tree, made from the 4-wide one without a second build. Each
 * 4-wide node's four children came from three binary splits of its range (bvh.h keeps
 * their order in split_rank), so the 4-wide tree is a binary SAH tree in disguise: a
 * part of it is a run of one node's slots, and opening a part splits it at its earliest
 * boundary (a single slot that is an inner node opens into that node's slots). An
 * 8-wide node starts from one part split in two and repeatedly opens its part with the
 * largest box surface (the greedy SAH choice) until it has eight, so nodes are full
 * and the tree is about half as deep as the 4-wide one. A part of at most CG_LEAF_MAX
 * spheres that would become a node of its own becomes one leaf instead (a visit fewer;
 * on a million spheres half the nodes fewer, 9 % faster). The float32 boxes are unions
 * of the 4-wide boxes (already padded and rounded outward: a union of floats is exact),
 * and the spheres are the 4-wide tree's, in its order, so both trees reach the same
 * spheres. Opening mergeable parts too (leaves of up to eight everywhere) measured 9 %
 * slower on 1,000 spheres.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bvh8.h"
#include "isa.h"
#include "slab.h"

/* Slots [first, last) of 4-wide node `node`, and their box. */
typedef struct {
    float lo[3], hi[3];
    uint32_t node;
    int first, last;
} part;

typedef struct {
    const cg_bvh *bvh;
    cg_node8 *nodes;
    int64_t count, capacity;
} collapser;

/* A plane moved out by CG_NODE8_PAD of its magnitude, rounded outward (infinite planes
 * stay). */
static float padded_low(float x) {
    return isfinite(x) ? round_down((double)x - CG_NODE8_PAD * fabs((double)x)) : x;
}

static float padded_high(float x) {
    return isfinite(x) ? round_up((double)x + CG_NODE8_PAD * fabs((double)x)) : x;
}

static void make_part(const cg_bvh *bvh, uint32_t node, int first, int last, part *p) {
    const cg_node *source = &bvh->nodes[node];
    p->node = node;
    p->first = first;
    p->last = last;
    for (int k = 0; k < 3; ++k) {
        p->lo[k] = INFINITY;
        p->hi[k] = -INFINITY;
        for (int c = first; c < last; ++c) {
            p->lo[k] = fminf(p->lo[k], source->box[k][c]);
            p->hi[k] = fmaxf(p->hi[k], source->box[k + 3][c]);
        }
    }
}

static float part_area(const part *p) {
    float x = p->hi[0] - p->lo[0], y = p->hi[1] - p->lo[1], z = p->hi[2] - p->lo[2];
    return x * y + y * z + z * x;
}

/* The 4-wide child a single-slot part stands for. */
static uint32_t part_child(const cg_bvh *bvh, const part *p) {
    return bvh->nodes[p->node].child[p->first];
}

static int is_leaf(const cg_bvh *bvh, const part *p) {
    return p->last - p->first == 1 && (part_child(bvh, p) & CG_LEAF);
}

/* Spheres under slots [first, last) of 4-wide node `node`, counted up to `limit` (the
 * count stops growing past it), and the first of them in *start (a leaf's encoding). */
static uint32_t spheres_under(const cg_bvh *bvh, uint32_t node, int first, int last,
                              uint32_t limit, uint32_t *start) {
    const cg_node *source = &bvh->nodes[node];
    uint32_t count = 0;
    for (int c = first; c < last && count <= limit; ++c) {
        uint32_t child = source->child[c], begin;
        if (child & CG_LEAF) {
            begin = child;
            count += (child & 7) + 1;
        } else {
            count += spheres_under(bvh, child, 0, __builtin_popcount(bvh->nodes[child].used),
                                   limit - count, &begin);
        }
        if (c == first) *start = begin;
    }
    return count;
}

/* A part of at most CG_LEAF_MAX spheres in all, as one leaf (the spheres under a part
 * are consecutive), or 0 when it has more. */
static uint32_t merged_leaf(const cg_bvh *bvh, const part *p) {
    uint32_t start = 0;
    uint32_t count = spheres_under(bvh, p->node, p->first, p->last, CG_LEAF_MAX, &start);
    if (count > CG_LEAF_MAX) return 0;
    return (start & ~7u) | (count - 1);
}

/* Opens part p (not a leaf) into out[0] and maybe out[1]: returns how many. */
static int open_part(const cg_bvh *bvh, const part *p, part *out) {
    uint32_t node = p->node;
    int first = p->first, last = p->last;
    if (last - first == 1) { /* an inner 4-wide child: its own slots */
        node = part_child(bvh, p);
        first = 0;
        last = __builtin_popcount(bvh->nodes[node].used);
        if (last == 1) {
            make_part(bvh, node, 0, 1, out);
            return 1;
        }
    }
    const cg_node *source = &bvh->nodes[node];
    int at = first + 1;
    for (int c = first + 2; c < last; ++c)
        if (source->split_rank[c - 1] < source->split_rank[at - 1]) at = c;
    make_part(bvh, node, first, at, &out[0]);
    make_part(bvh, node, at, last, &out[1]);
    return 2;
}

/* The 8-wide node over part `whole` and everything below it; -1 on failure. */
static int64_t collapse(collapser *b, const part *whole) {
    part parts[CG_BVH8_WIDTH];
    parts[0] = *whole;
    int count = 1;
    for (;;) {
        int widest = -1;
        float widest_area = -1.0f;
        for (int i = 0; i < count; ++i) {
            if (is_leaf(b->bvh, &parts[i])) continue;
            float area = part_area(&parts[i]);
            if (widest < 0 || area > widest_area) {
                widest = i;
                widest_area = area;
            }
        }
        if (widest < 0 || count == CG_BVH8_WIDTH) break;
        part opened[2];
        int made = open_part(b->bvh, &parts[widest], opened);
        parts[widest] = opened[0];
        if (made == 2) parts[count++] = opened[1];
    }
    if (b->count == b->capacity) {
        int64_t capacity = b->capacity ? 2 * b->capacity : 64;
        cg_node8 *nodes = realloc(b->nodes, sizeof(cg_node8) * (size_t)capacity);
        if (!nodes) return -1;
        b->nodes = nodes;
        b->capacity = capacity;
    }
    int64_t at = b->count++;
    cg_node8 node;
    for (int c = 0; c < CG_BVH8_WIDTH; ++c) {
        for (int k = 0; k < 3; ++k) {
            node.box[k][c] = c < count ? padded_low(parts[c].lo[k]) : INFINITY;
            node.box[k + 3][c] = c < count ? padded_high(parts[c].hi[k]) : -INFINITY;
        }
        node.child[c] = CG_EMPTY;
    }
    for (int c = 0; c < count; ++c) {
        uint32_t child;
        if (is_leaf(b->bvh, &parts[c])) {
            child = part_child(b->bvh, &parts[c]);
        } else if ((child = merged_leaf(b->bvh, &parts[c])) != 0) {
            /* a node of a few small leaves would cost a visit more than one leaf */
        } else {
            int64_t inner = collapse(b, &parts[c]);
            if (inner < 0) return -1;
            child = (uint32_t)inner;
        }
        node.child[c] = child;
    }
    b->nodes[at] = node;
    return at;
}

int32_t cg_bvh8_build(cg_bvh *bvh) {
    collapser b = {bvh, NULL, 0, 0};
    part root; /* every slot of the 4-wide root (one leaf for a handful of spheres) */
    make_part(bvh, 0, 0, __builtin_popcount(bvh->nodes[0].used), &root);
    if (collapse(&b, &root) < 0) {
        free(b.nodes);
        return CG_ERR_MEMORY;
    }
    bvh->node8_memory = malloc(sizeof(cg_node8) * (size_t)b.count + CG_NODE8_ALIGN);
    if (!bvh->node8_memory) {
        free(b.nodes);
        return CG_ERR_MEMORY;
    }
    uintptr_t address = (uintptr_t)bvh->node8_memory;
    bvh->nodes8 =
        (cg_node8 *)(address + (CG_NODE8_ALIGN - address % CG_NODE8_ALIGN) % CG_NODE8_ALIGN);
    memcpy(bvh->nodes8, b.nodes, sizeof(cg_node8) * (size_t)b.count);
    free(b.nodes);
    bvh->node8_count = b.count;
    return CG_OK;
}

const cg_bvh8_kernels *cg_bvh8_for(const cg_bvh *bvh) {
#if defined(__x86_64__) || defined(_M_X64)
    if (!bvh->nodes8) return NULL;
    switch (cg_isa_current()) {
    case CG_ISA_AVX2: return &cg_bvh8_avx2;
    case CG_ISA_AVX512: return &cg_bvh8_avx512;
    default: return NULL;
    }
#else
    (void)bvh;
    return NULL;
#endif
}
