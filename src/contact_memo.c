/* contact_memo.c — a wheel's last contact lookup kept (contact.h, contact_table_lookup_memo):
 * the same arguments, bit for bit, give the stored geometry instead of a new search. */
#include "contact.h"

#include <string.h>

int contact_table_lookup_memo(const struct contact_table *t, struct contact_memo *memo, double ds_m,
                              double dphi_rad, double gap_ref_m, double dz_m, struct contact_geometry *g)
{
    const double key[4] = {ds_m, dphi_rad, gap_ref_m, dz_m};
    const double held[4] = {memo->ds_m, memo->dphi_rad, memo->gap_ref_m, memo->dz_m};
    /* bits, not values: -0 and 0 may look up differently, and a NaN is its own key */
    if (!memo->valid || memo->table != t || memcmp(key, held, sizeof key) != 0) {
        memo->rc = contact_table_lookup_at(t, ds_m, dphi_rad, gap_ref_m, dz_m, &memo->g);
        memo->table = t;
        memo->ds_m = ds_m;
        memo->dphi_rad = dphi_rad;
        memo->gap_ref_m = gap_ref_m;
        memo->dz_m = dz_m;
        memo->valid = 1;
    }
    *g = memo->g;
    return memo->rc;
}
