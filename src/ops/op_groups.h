/* op_groups.h - fields shared by many operations, declared once: how an
 * input is read (--frame, --raw ...), which slice of a volume a 2-D
 * operation takes (--axis, --index), and the output options (-o, --window,
 * --json, --repeat, --threads, --no-labels). */
#ifndef ANAMICA_OP_GROUPS_H
#define ANAMICA_OP_GROUPS_H

#include "op.h"

/* Appends the groups a->op's input kind and flags call for to a->f. */
void op_groups_add(OpArgs *a);
/* True when f is one of the shared fields (help lists them apart). */
bool op_field_shared(const OpField *f);
/* The group's title for help ("input", "slice", "output"), or NULL. */
const char *op_field_group(const OpField *f);

#endif
