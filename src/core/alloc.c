/* The replaceable allocator: every allocation of the library goes through here, so that an
 * embedding program can supply its own and tests can make allocations fail. */
#include <stdlib.h>
#include <string.h>

#include "internal.h"

static void *default_alloc(void *ctx, size_t size)
{
    (void)ctx;
    return malloc(size);
}

static void default_release(void *ctx, void *ptr)
{
    (void)ctx;
    free(ptr);
}

static ch_allocator current = {default_alloc, default_release, NULL};

void ch_set_allocator(const ch_allocator *allocator)
{
    if (allocator && allocator->alloc && allocator->release)
        current = *allocator;
    else
        current = (ch_allocator){default_alloc, default_release, NULL};
}

void *ch_alloc(size_t size) { return current.alloc(current.ctx, size ? size : 1); }

void *ch_calloc(size_t count, size_t size)
{
    if (size && count > (size_t)-1 / size)
        return NULL;
    void *p = ch_alloc(count * size);
    if (p)
        memset(p, 0, count * size);
    return p;
}

void ch_free(void *ptr)
{
    if (ptr)
        current.release(current.ctx, ptr);
}
