// vkisect: the part the finish kernels share (GLSL only). A hits query runs
// count, offsets (exclusive prefix sums of the counts, per A element), fill
// and finish. Fill stores only each hit's B index, at its A element's offset
// plus its rank in B order: one 4-byte store per tested pair where a full
// record costs one store per field (on lavapipe every store of a divergent
// branch is evaluated per pair, BENCHMARKS.md). Finish then completes each
// stored record, one record per step, with the full classification.
//
// The including shader declares `counts` (binding 2: the offsets), `counter`
// (binding 6) and the push constants before including this file.
//
// Records finished: [hit_range_begin(), hit_range_end()) of the hits binding,
// where offsets are counts[i] - out_base:
// - begin: the offset of the dispatch's first A element (a_begin), or the
//   end when the dispatch has no A element;
// - end: out_capacity (the host API passes the sub-range's hit count), and
//   with PAIR_FLAG_RANGE_FROM_COUNTER no further than the HitCounter's total
//   (the record API: the running total after this tile's scan).
// The host dispatches a fixed grid; each invocation steps through the range
// with the grid's size as stride (at most out_capacity / 65536 steps of
// about 20 loop iterations each: inside llvmpipe's loop cap for every
// capacity a binding can hold).

#ifndef VKISECT_HIT_FINISH_GLSL
#define VKISECT_HIT_FINISH_GLSL

uint hit_range_end();

uint hit_range_begin()
{
    // A dispatch without A elements (a tile past a count read from a buffer)
    // has no records: its range is empty, not the earlier tiles' records.
    return pair_a_end() > pc.a_begin ? counts[pc.a_begin] - pc.out_base : hit_range_end();
}

uint hit_range_end()
{
    uint end = pc.out_capacity;
    if ((pc.flags & PAIR_FLAG_RANGE_FROM_COUNTER) != 0u) {
        end = min(end, counter.hits);
    }
    return end;
}

// The local A index whose hits hold record `index` (index >= hit_range_begin()):
// the last A element whose offset is at most `index` (elements without hits
// share their successor's offset and are skipped).
uint hit_owner(uint index)
{
    uint lo = pc.a_begin;
    uint hi = pair_a_end();
    while (hi - lo > 1u) {
        uint mid = lo + (hi - lo) / 2u;
        if (counts[mid] - pc.out_base <= index) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    return lo;
}

#endif
