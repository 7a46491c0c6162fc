/* vibopt.h: the whole public API of libvibopt. */
#ifndef VIBOPT_H
#define VIBOPT_H

#include "vibopt/status.h"
#include "vibopt/problem.h"
#include "vibopt/assemble.h"
#include "vibopt/modal.h"
#include "vibopt/static.h"
#include "vibopt/shock.h"
#include "vibopt/harmonic.h"
#include "vibopt/tra.h"
#include "vibopt/objective.h"
#include "vibopt/parallel.h"
#include "vibopt/optimize.h"
#include "vibopt/analysis.h"
#include "vibopt/robust.h"
#include "vibopt/results.h"
#include "vibopt/summary.h"
#include "vibopt/report.h"
#include "vibopt/run.h"
#include "vibopt/study.h"

#endif
