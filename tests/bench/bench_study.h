/* bench_study.h: reading a study of 10000 variants, as --check does (tests/bench/bench_study.c). */
#ifndef VO_BENCH_STUDY_H
#define VO_BENCH_STUDY_H

/* bench_study: load a generated four-mount problem with the largest study the reader accepts
 * (10000 variants, each built and loaded) and print the wall time (the path argument, the
 * engine file bench.c passes every file case, is not used). */
void bench_study(const char *unused);

#endif
