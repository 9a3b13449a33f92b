/* Which invariants the exact motion of a rigid body keeps, and why: each effect says what it
 * does to each invariant (its keeps callback, in its file); this file holds the reasons that
 * belong to the body itself and the special cases (Lagrange, Kovalevskaya). */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "rb_effect.h"

void ch_rb_say(char *why, size_t len, const char *fmt, ...)
{
    if (!why || !len)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(why, len, fmt, ap);
    va_end(ap);
}

/* The first effect that breaks invariant i writes why and returns NOT_KEPT; otherwise the
 * effects' notes are collected in notes. */
static ch_rb_keeping effects_keep(const ch_rigid_body *rb, int i, char *why, size_t len,
                                  char *notes, size_t notes_len)
{
    notes[0] = '\0';
    for (int e = 0; e < rb->n_effects; e++) {
        const ch_rb_effect *eff = rb->effects[e];
        char note[400];
        if (!eff->keeps)
            continue;
        if (eff->keeps(rb, i, note, sizeof note) == CH_RB_NOT_KEPT) {
            ch_rb_say(why, len, "%s", note);
            return CH_RB_NOT_KEPT;
        }
        size_t used = strlen(notes);
        snprintf(notes + used, notes_len - used, "%s", note);
    }
    return CH_RB_KEPT;
}

ch_rb_keeping ch_rigid_body_invariant_kept(const ch_rigid_body *rb, int i, char *why, size_t len)
{
    ch_rb_say(why, len, "%s", "");
    if (!rb || i < 0 || i >= rb->system.n_invariants) {
        ch_rb_say(why, len, "no invariant of index %d", i);
        return CH_RB_NOT_KEPT;
    }
    const char *name = rb->invariant_names[i];
    char notes[800];
    if (i == CH_RB_ENERGY || i == CH_RB_AREA) {
        if (effects_keep(rb, i, why, len, notes, sizeof notes) == CH_RB_NOT_KEPT)
            return CH_RB_NOT_KEPT;
        if (i == CH_RB_ENERGY)
            ch_rb_say(why, len, "H* has no explicit t dependence%s", notes);
        else
            ch_rb_say(why, len,
                      "y . gamma, the vertical component of the absolute angular momentum: no "
                      "applied moment about the vertical%s",
                      notes);
        return CH_RB_KEPT;
    }
    if (i == CH_RB_NORM) {
        ch_rb_say(why, len,
                  "the operators X_s keep |lambda| = 1; a method moves off it unless it is a "
                  "group or projection method");
        return CH_RB_KEPT;
    }
    if (i == CH_RB_GAMMA_NORM) {
        ch_rb_say(why, len, "|gamma| = |lambda|^2, kept with the norm");
        return CH_RB_KEPT;
    }
    if (!strcmp(name, "lagrange_y3")) {
        ch_rb_say(why, len,
                  "A = B and r_c on the symmetry axis: neither gravity nor w0 has a moment "
                  "about it, and the frame and gauge terms leave y3 alone");
        return CH_RB_KEPT;
    }
    if (!strcmp(name, "kovalevskaya")) {
        ch_rb_say(why, len,
                  "A = B = 2C, z0 = 0 (Kovalevskaya 1889), in absolute variables y, gamma; the "
                  "effective g includes a constant vertical w0");
        return CH_RB_KEPT;
    }
    ch_rb_say(why, len, "%s: nothing is known about it", name);
    return CH_RB_NOT_KEPT;
}
