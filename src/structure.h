/* aesim (internal) — the structure of a section: its dof table, mass, damping and stiffness
 * matrices over that table, nonlinear springs, and the solve for the accelerations.
 *
 * Adding a dof kind: a row of DOF_KINDS in structure.c, its keys in scenario.c, and the
 * aerodynamic models' load on it (ae_aero_out.F). */
#ifndef AESIM_STRUCTURE_H
#define AESIM_STRUCTURE_H

#include <stddef.h>
#include "aesim/model.h"
#include "aesim/scenario.h"

typedef struct ae_structure {
  size_t n;                  /* dofs in the table */
  ae_dof dof[AE_MAX_DOFS];   /* q at state index i, q̇ at n + i */
  int index[AE_MAX_DOFS];    /* table index of each ae_dof_kind, −1 if absent */
  double M[AE_MAX_DOFS][AE_MAX_DOFS], C[AE_MAX_DOFS][AE_MAX_DOFS], K[AE_MAX_DOFS][AE_MAX_DOFS];
  double k3[AE_MAX_DOFS], freeplay[AE_MAX_DOFS];
  size_t n_moving;
  size_t moving[AE_MAX_DOFS]; /* table indices of the moving dofs, in table order */
} ae_structure;

/* The table: heave and pitch always (moving or locked), sway when it moves. */
void ae_structure_init(ae_structure *s, const ae_params *p);

/* Internal forces C q̇ + K g(q) + k3∘q³ per table dof (g: the freeplay dead band). damping
 * and spring are the two parts. */
void ae_structure_forces(const ae_structure *s, const double *q, const double *qdot,
                         double *damping, double *spring);

/* Kinetic ½ q̇ᵀ M q̇ plus the potential of every spring, J/m. */
double ae_structure_energy(const ae_structure *s, const double *q, const double *qdot);

/* Power dissipated by the dampers, q̇ᵀ C q̇, W/m. */
double ae_structure_dissipation(const ae_structure *s, const double *qdot);

/* Solve Mt q̈ = f over the moving dofs (locked ones get q̈ = 0). Mt over the table.
 * Returns 0, or −1 if that block of Mt is singular. */
int ae_structure_solve(const ae_structure *s, const double Mt[AE_MAX_DOFS][AE_MAX_DOFS],
                       const double *f, double *qdd);

#endif
