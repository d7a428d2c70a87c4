/* SPDX-License-Identifier: GPL-3.0-or-later
 * SPDX-FileCopyrightText: 2026 CG Geometry developers
 *
 * bvh8_build.c: the 8-wide tree, made from the 4-wide one by collapsing: each 8-wide
 * node starts from a 4-wide node's children and repeatedly opens the inner child with
 * the largest box surface (its four slots replace it) while the children fit in eight.
 * The float32 boxes are copied as they are (already padded and rounded outward), the
 * leaves are the 4-wide tree's leaves, so both trees reach the same spheres.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bvh8.h"
#include "isa.h"

typedef struct {
    float lo[3], hi[3];
    uint32_t child;
} slot;

typedef struct {
    const cg_bvh *bvh;
    cg_node8 *nodes;
    int64_t count, capacity;
} collapser;

static float slot_area(const slot *s) {
    float x = s->hi[0] - s->lo[0], y = s->hi[1] - s->lo[1], z = s->hi[2] - s->lo[2];
    return x * y + y * z + z * x;
}

/* Appends the children of 4-wide node `index` to slots[]; returns the new count. */
static int open_node(const cg_bvh *bvh, uint32_t index, slot *slots, int count) {
    const cg_node *node = &bvh->nodes[index];
    for (int c = 0; c < CG_BVH_WIDTH; ++c) {
        if (!(node->used >> c & 1)) continue;
        slot *s = &slots[count++];
        for (int k = 0; k < 3; ++k) {
            s->lo[k] = node->box[k][c];
            s->hi[k] = node->box[k + 3][c];
        }
        s->child = node->child[c];
    }
    return count;
}

static int inner_children(const cg_bvh *bvh, uint32_t index) {
    return __builtin_popcount(bvh->nodes[index].used);
}

/* The 8-wide node for 4-wide node `index` and everything below it; -1 on failure. */
static int64_t collapse(collapser *b, uint32_t index) {
    slot slots[CG_BVH8_WIDTH + CG_BVH_WIDTH];
    int count = open_node(b->bvh, index, slots, 0);
    for (;;) {
        int widest = -1;
        float widest_area = -1.0f;
        for (int i = 0; i < count; ++i) {
            uint32_t child = slots[i].child;
            if (child & CG_LEAF || count - 1 + inner_children(b->bvh, child) > CG_BVH8_WIDTH)
                continue;
            float area = slot_area(&slots[i]);
            if (area > widest_area || widest < 0) {
                widest = i;
                widest_area = area;
            }
        }
        if (widest < 0) break;
        uint32_t opened = slots[widest].child;
        slots[widest] = slots[--count];
        count = open_node(b->bvh, opened, slots, count);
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
            node.box[k][c] = c < count ? slots[c].lo[k] : INFINITY;
            node.box[k + 3][c] = c < count ? slots[c].hi[k] : -INFINITY;
        }
        node.child[c] = CG_EMPTY;
    }
    for (int c = 0; c < count; ++c) {
        uint32_t child = slots[c].child;
        if (!(child & CG_LEAF)) {
            int64_t inner = collapse(b, child);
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
    if (collapse(&b, 0) < 0) {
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
