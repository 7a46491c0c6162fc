/* vibopt.h: the whole public API of libvibopt. */
#ifndef VIBOPT_H
#define VIBOPT_H

#include "vibopt/status.h"
#include "vibopt/problem.h"
#include "vibopt/assemble.h"
#include "vibopt/modal.h"
#include "vibopt/static.h"
#include "vibopt/analysis.h"
#include "vibopt/results.h"
#include "vibopt/summary.h"

#endif
