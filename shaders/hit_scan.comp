#version 450
// vkisect: turns one tile's per-A hit counts into the offsets where the fill
// kernel writes each element's hits, on the device (the record API's hits
// query; the host API computes the same offsets on the host).
//
// counts[i] for the local A indices [0, pair_a_end()) becomes the exclusive
// prefix sum plus the query's running total (the hits of earlier tiles), and
// the HitCounter gets the new running total and the indirect commands for
// `out_capacity` stored records. With PAIR_FLAG_UNFINISHED_COUNTS (recorded
// scene hits), a count of 0xffffffff (BVH_UNFINISHED) adds nothing and sets
// the total to 0xffffffff for good: the records are then incomplete. One workgroup of 256 invocations walks the
// counts 256 at a time (a_end / 256 * 9 loop iterations: the host keeps a
// tile below 2^19 elements, inside llvmpipe's per-invocation loop limit).
#extension GL_GOOGLE_include_directive : require

#include "common/pair_kernel.glsl"

layout(local_size_x = 256) in;

layout(std430, set = 0, binding = 2) buffer Counts { uint counts[]; };
layout(std430, set = 0, binding = 6) buffer Counter { HitCounter counter; };

shared uint partial[256];
shared uint unfinished_seen;

void main()
{
    uint lid = gl_LocalInvocationID.x;
    uint n = pair_a_end();
    if (lid == 0u) {
        unfinished_seen = 0u;
    }
    // Read by every invocation before the first barrier; written by
    // invocation 0 after the last one.
    const uint UNFINISHED = 0xffffffffu;
    bool marks = (pc.flags & PAIR_FLAG_UNFINISHED_COUNTS) != 0u;
    uint carry = (pc.flags & PAIR_FLAG_FIRST_TILE) != 0u ? 0u : counter.hits;
    bool unfinished = marks && carry == UNFINISHED;
    carry = unfinished ? 0u : carry;
    barrier(); // unfinished_seen cleared
    for (uint base = 0u; base < n; base += 256u) {
        uint i = base + lid;
        uint v = i < n ? counts[i] : 0u;
        if (marks && v == UNFINISHED) {
            v = 0u;
            unfinished_seen = 1u; // read after the last barrier
        }
        partial[lid] = v;
        barrier();
        for (uint offset = 1u; offset < 256u; offset <<= 1u) {
            uint t = lid >= offset ? partial[lid - offset] : 0u;
            barrier();
            partial[lid] += t;
            barrier();
        }
        if (i < n) {
            counts[i] = carry + partial[lid] - v;
        }
        carry += partial[255];
        barrier();
    }
    barrier();
    if (lid == 0u) {
        if (unfinished || unfinished_seen != 0u) {
            carry = UNFINISHED;
        }
        uint stored = min(carry, pc.out_capacity);
        counter.hits = carry;
        counter.vertex_count = stored;
        counter.instance_count = 1u;
        counter.first_vertex = 0u;
        counter.first_instance = 0u;
        counter.groups_x = (stored + 63u) / 64u;
        counter.groups_y = 1u;
        counter.groups_z = 1u;
    }
}
