/* cli_accuracy.h - the printing of `isosweep accuracy`: the table with its worst analyses, or
 * one JSON object, of a study (study.h) run over cases x levels per record. Not installed. */
#ifndef ISOSWEEP_CLI_ACCURACY_H
#define ISOSWEEP_CLI_ACCURACY_H

#include <stddef.h>
#include <stdio.h>

#include "isosweep/study.h"

void isw_cli_acc_json(const isw_study *s, const isw_study_candidate *ref,
                      const isw_study_candidate *c, size_t nc, size_t ncases, size_t nlevels);
void isw_cli_acc_text(const isw_study *s, const isw_study_candidate *ref,
                      const isw_study_candidate *c, size_t nc, size_t ncases, size_t nlevels);
/* The help's lines on the measures: per measure its comparison, floor and tolerances. */
void isw_cli_acc_help_measures(FILE *fp);

#endif
