/* core/sha256.h: SHA-256 of a buffer or a file, for the reproducibility lines (internal). */
#ifndef VO_SHA256_H
#define VO_SHA256_H

#include <stddef.h>
#include <stdint.h>

typedef struct vo_sha256 {
    uint32_t h[8];
    uint64_t len;
    unsigned char buf[64];
    size_t fill;
} vo_sha256;

void vo_sha256_init(vo_sha256 *c);
void vo_sha256_update(vo_sha256 *c, const void *data, size_t len);
void vo_sha256_final(vo_sha256 *c, char hex[65]);
void vo_sha256_hex(const void *data, size_t len, char hex[65]);
/* 0 on success, -1 when the file cannot be read. */
int vo_sha256_file(const char *path, char hex[65]);

#endif
