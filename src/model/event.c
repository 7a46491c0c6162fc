/* model/event.c: a drive event's crank moment over time (contract 11.2). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "model/event.h"

double vo_event_table(const double *x, const double *m, size_t n, double at)
{
    if (n == 0)
        return 0;
    if (n == 1 || at <= x[0])
        return m[0];
    if (at >= x[n - 1])
        return m[n - 1];
    size_t i = 1;
    while (x[i] < at)
        i++;
    double s = (at - x[i - 1]) / (x[i] - x[i - 1]);
    return m[i - 1] + (m[i] - m[i - 1]) * s;
}

double vo_event_speed(const vo_event *e, double t)
{
    return vo_event_table(e->speed_t, e->speed_n, e->nspeed, t);
}

/* Segment by segment: over [t_i, t_i + tau] the speed is n_i + s tau, whose integral is
 * n_i tau + s tau^2 / 2; after the last row the speed is held. */
double vo_event_angle(const vo_event *e, double t)
{
    const double *tt = e->speed_t, *nn = e->speed_n;
    size_t n = e->nspeed;
    double rev = 0;
    for (size_t i = 0; i + 1 < n && t > tt[i]; i++) {
        double h = tt[i + 1] - tt[i], tau = fmin(t, tt[i + 1]) - tt[i];
        double s = (nn[i + 1] - nn[i]) / h;
        rev += nn[i] * tau + 0.5 * s * tau * tau;
    }
    if (n && t > tt[n - 1])
        rev += nn[n - 1] * (t - tt[n - 1]);
    return 2 * VO_PI * rev;
}

double vo_event_moment(const vo_event *e, double t)
{
    switch (e->kind) {
    case VO_EVENT_TORQUE:
        return vo_event_table(e->torque_x, e->torque_m, e->ntorque, t);
    case VO_EVENT_ORDER:
        return vo_event_table(e->torque_x, e->torque_m, e->ntorque, vo_event_speed(e, t)) *
               sin(e->order * vo_event_angle(e, t));
    }
    return 0;
}

static void point_tables(vo_event *e, size_t nt, size_t ns)
{
    e->ntorque = nt;
    e->nspeed = ns;
    e->torque_x = e->data;
    e->torque_m = e->data + nt;
    e->speed_t = ns ? e->data + 2 * nt : NULL;
    e->speed_n = ns ? e->data + 2 * nt + ns : NULL;
}

int vo_event_alloc(vo_event *e, size_t nt, size_t ns)
{
    free(e->data);
    e->data = calloc(2 * (nt + ns) + 1, sizeof(double));
    if (!e->data) {
        e->ntorque = e->nspeed = 0;
        return 0;
    }
    point_tables(e, nt, ns);
    return 1;
}

void vo_event_list_free(vo_event *e, size_t n)
{
    for (size_t i = 0; e && i < n; i++) {
        free(e[i].name);
        free(e[i].data);
    }
    free(e);
}

vo_event *vo_event_list_copy(const vo_event *e, size_t n, int *ok)
{
    if (n == 0)
        return NULL;
    vo_event *c = calloc(n, sizeof *c);
    if (!c) {
        *ok = 0;
        return NULL;
    }
    for (size_t i = 0; i < n; i++) {
        c[i] = e[i];
        size_t len = strlen(e[i].name) + 1, words = 2 * (e[i].ntorque + e[i].nspeed) + 1;
        c[i].name = malloc(len);
        c[i].data = malloc(words * sizeof(double));
        if (!c[i].name || !c[i].data) {
            c[i].ntorque = c[i].nspeed = 0;
            vo_event_list_free(c, i + 1);
            *ok = 0;
            return NULL;
        }
        memcpy(c[i].name, e[i].name, len);
        memcpy(c[i].data, e[i].data, words * sizeof(double));
        point_tables(&c[i], e[i].ntorque, e[i].nspeed);
    }
    return c;
}
