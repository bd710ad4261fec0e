/* bswap.h - byte-order helpers for file readers and writers (core, inline). */
#ifndef ANAMICA_BSWAP_H
#define ANAMICA_BSWAP_H

#include <stddef.h>
#include <stdint.h>
#include <string.h>

static inline uint16_t bswap_u16(uint16_t x) { return (uint16_t)((x >> 8) | (x << 8)); }
static inline uint32_t bswap_u32(uint32_t x) { return __builtin_bswap32(x); }
static inline uint64_t bswap_u64(uint64_t x) { return __builtin_bswap64(x); }

/* Swaps n elements of `size` bytes (1, 2, 4 or 8) in place. */
static inline void
bswap_array(void *buf, size_t n, size_t size)
{
    uint8_t *p = buf;
    if (size == 2) {
        for (size_t i = 0; i < n; i++, p += 2) {
            uint16_t x; memcpy(&x, p, 2); x = bswap_u16(x); memcpy(p, &x, 2);
        }
    } else if (size == 4) {
        for (size_t i = 0; i < n; i++, p += 4) {
            uint32_t x; memcpy(&x, p, 4); x = bswap_u32(x); memcpy(p, &x, 4);
        }
    } else if (size == 8) {
        for (size_t i = 0; i < n; i++, p += 8) {
            uint64_t x; memcpy(&x, p, 8); x = bswap_u64(x); memcpy(p, &x, 8);
        }
    }
}

static inline int
bswap_host_is_little(void)
{
    const uint16_t one = 1;
    uint8_t b;
    memcpy(&b, &one, 1);
    return b == 1;
}

#endif
