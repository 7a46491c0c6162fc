/* report/report_orders.c: the report's engine-order section: per order sweep the mounts'
 * peak forces in dB and their engine speeds, the force-against-speed plots and the Campbell
 * diagram (plots in report/plot_orders.c). */
#include <math.h>
#include <stdio.h>
#include "vibopt/harmonic.h"
#include "report/report_impl.h"

const char *vo_rep_order_text(const vo_harmonic *h, char *buf, size_t len)
{
    snprintf(buf, len, "%g", h->order);
    return buf;
}

int vo_harmonic_has_vector(const vo_harmonic *h)
{
    for (int i = 0; i < 3; i++)
        if (h->force[i] != 0 || h->moment[i] != 0)
            return 1;
    return h->kind == VO_HARM_UNBALANCE;
}

const char *vo_rep_peak_at(const vibopt_harmonic_result *x, double f, char *buf, size_t len)
{
    if (x->is_order)
        snprintf(buf, len, "%.1f", 60 * f / x->order);
    else
        snprintf(buf, len, "%.3f", f);
    return buf;
}

static int has_order_sweep(const vibopt_problem *p)
{
    for (size_t i = 0; i < p->nharmonics; i++)
        if (p->harmonics[i].is_order)
            return 1;
    return 0;
}

/* Per mount and design: each axis' peak force in dB re 1 N and the engine speed of it. */
static void order_force_table(const vo_rep *r, size_t idx, vo_doc *d)
{
    static const char *const h[] = {"mount", "design", "peak force u (dB re 1 N)", "v", "w",
                                    "at u (rpm)", "v", "w", NULL};
    vo_doc_table_head(d, h);
    for (size_t m = 0; m < r->p[0]->nmounts; m++)
        for (size_t k = 0; k < r->ndesigns; k++) {
            const vibopt_harmonic_result *x = vibopt_harmonic_get(r->harm[k], idx);
            const vibopt_harmonic_mount_peak *pk = &x->mounts[m];
            vo_doc_cell(d, "%s", r->p[k]->mounts[m].name);
            vo_doc_cell(d, "%s", r->label[k]);
            for (int a = 0; a < 3; a++)
                if (pk->peak_force[a] > 0)
                    vo_doc_cell(d, "%.1f", 20 * log10(pk->peak_force[a]));
                else
                    vo_doc_cell(d, "-");
            for (int a = 0; a < 3; a++)
                if (pk->peak_force[a] > 0)
                    vo_doc_cell(d, "%.0f", 60 * pk->frequency_of_force[a] / x->order);
                else
                    vo_doc_cell(d, "-");
            vo_doc_row(d);
        }
    vo_doc_table_end(d);
}

void vo_rep_orders(vo_rep *r, vo_doc *d)
{
    const vibopt_problem *p = r->p[0];
    char title[160], file[160], id[32], ord[32];
    if (!has_order_sweep(p))
        return;   /* no section (and no change to a report without order sweeps) */
    vo_doc_heading(d, 1, "orders", "Engine orders: mount forces against engine speed");
    if (!r->harm_ok[0] || (r->ndesigns > 1 && !r->harm_ok[1])) {
        vo_doc_para(d, "The order sweeps could not be computed for every design.");
        return;
    }
    vo_doc_para(d, "Each order sweep runs over engine speed: the excitation frequency is order "
                   "x rpm / 60, and the grid holds the speeds at which an order excites a "
                   "natural frequency. Forces are the amplitudes each mount passes on, per "
                   "local axis, in dB re 1 N (20 log10(F / 1 N); 6 dB is twice the force).");
    for (size_t i = 0; i < p->nharmonics; i++) {
        const vo_harmonic *h = &p->harmonics[i];
        if (!h->is_order)
            continue;
        snprintf(title, sizeof title, "Order %s: %s (%.0f-%.0f rpm)", vo_rep_order_text(h, ord, sizeof ord),
                 h->name, 60 * h->speed[0], 60 * h->speed[1]);
        snprintf(id, sizeof id, "orders-%zu", i + 1);
        vo_doc_heading(d, 2, id, title);
        order_force_table(r, i, d);
        snprintf(file, sizeof file, "plot-orders-%zu.svg", i + 1);
        vo_rep_plot(r, d, vo_plot_order_forces, i, file,
                    "Force each mount passes on (magnitude of its u, v, w forces, dB re 1 N) "
                    "against engine speed; dashed: the design as given.");
    }
    vo_doc_heading(d, 2, "campbell", "Campbell diagram");
    vo_rep_plot(r, d, vo_plot_campbell, 0, "plot-campbell.svg",
                "Natural frequencies (horizontal lines; thin grey: the design as given) "
                "against engine speed, with the order lines f = order x rpm / 60 of the order "
                "sweeps and the engine block, their crossings with the modes (diamonds: the "
                "speeds where an order excites a mode) and the idle and cruise speed bands "
                "(shaded).");
}
