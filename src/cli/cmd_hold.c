// cmd_hold.c - sinew hold: option parsing, then the library's sinew_hold (src/api/hold.c),
// sinew_write_excitation, and a data at the held state for the report.
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "sinew/sinew.h"

static const char help[] =
    "usage: sinew hold LIMB.xml --pose JOINT=DEG ... --out FILE.csv [--cocontraction C]\n"
    "                  [--torque JOINT=NM ...] [--set-param KEY=VALUE ...] [--dt S]\n"
    "\n"
    "Finds constant excitations that hold the limb at rest at the pose against gravity (and\n"
    "external joint torques), with the least sum of squared steady-state activations (static\n"
    "optimisation on Virtual Muscle's own steady state), and writes them to FILE.csv as an\n"
    "excitation table (t = 0, one column per muscle) for sinew run --excitation. Prints the\n"
    "residual torque per joint and every muscle's held state (force, fascicle, activation,\n"
    "afferents). Exit 1 if the pose cannot be held with excitations in [C, 1].\n"
    "  --pose J=DEG       joint angle (repeatable; joints not given keep the model's init)\n"
    "  --cocontraction C  floor on every muscle's excitation, in [0, 1) (default 0)\n"
    "  --torque J=NM      external torque about joint J held against [N m], positive along\n"
    "                     increasing angle (repeatable)\n"
    "  --set-param K=V    override a limb-file parameter (repeatable), as sinew run takes it\n"
    "  --dt S             the muscle core's step while settling (default 0.001)\n"
    "  --out FILE.csv     the excitation table (- : stdout)\n";

// "JOINT=NM" into tau[joint]
static int joint_torque_setting(const sinew_model* m, const char* text, double* tau) {
  const char* eq = strchr(text, '=');
  char name[128];
  if (!eq || eq == text || (size_t)(eq - text) >= sizeof name) {
    fprintf(stderr, "sinew hold: --torque takes JOINT=NM, got '%s'\n", text);
    return -1;
  }
  memcpy(name, text, (size_t)(eq - text));
  name[eq - text] = '\0';
  int j = sinew_model_index(m, SINEW_JOINT, name);
  if (j < 0) {
    fprintf(stderr, "sinew hold: --torque: %s has no joint '%s'\n", sinew_model_file(m), name);
    return -1;
  }
  return cli_number("--torque", eq + 1, -1e6, 1e6, &tau[j]);
}

int cmd_hold(int argc, char** argv) {
  static const struct option opts[] = {{"pose", required_argument, 0, 'q'},      {"out", required_argument, 0, 'O'},
                                       {"cocontraction", required_argument, 0, 'C'},
                                       {"torque", required_argument, 0, 'T'},    {"set-param", required_argument, 0, 'S'},
                                       {"dt", required_argument, 0, 't'},        {"help", no_argument, 0, 'h'},
                                       {0, 0, 0, 0}};
  const char* poses[64];
  const char* torques[64];
  int npose = 0, ntorque = 0, c;
  const char* out = NULL;
  double cocontraction = 0.0, dt = 1e-3;
  cli_params* params = calloc(1, sizeof *params);
  if (!params) return EXIT_RUN_FAILED;
  int status = EXIT_BAD_INPUT;
  sinew_model* m = NULL;
  sinew_data* d = NULL;
  double *q = NULL, *tau = NULL, *u = NULL, *res = NULL;
  optind = 1;
  while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
    switch (c) {
      case 'q':
      case 'T':
        if ((c == 'q' ? npose : ntorque) == 64) {
          fputs("sinew hold: at most 64 --pose and 64 --torque\n", stderr);
          goto done;
        }
        if (c == 'q') poses[npose++] = optarg;
        else torques[ntorque++] = optarg;
        break;
      case 'O': out = optarg; break;
      case 'C':
        if (cli_number("--cocontraction", optarg, 0.0, 1.0 - 1e-12, &cocontraction)) goto done;
        break;
      case 'S':
        if (cli_param(params, optarg)) goto done;
        break;
      case 't':
        if (cli_positive("--dt", optarg, &dt)) goto done;
        break;
      case 'h': fputs(help, stdout); status = 0; goto done;
      default: fputs(help, stderr); goto done;
    }
  }
  if (optind != argc - 1 || !out) {
    fputs(help, stderr);
    goto done;
  }
  sinew_error err;
  m = sinew_load_overrides(argv[optind], params->key, params->value, params->n, &err);
  if (!m) {
    cli_print_error(&err);
    goto done;
  }
  int nj = sinew_model_count(m, SINEW_JOINT), nm = sinew_model_count(m, SINEW_MUSCLE);
  q = calloc((size_t)nj + 1, sizeof *q);
  tau = calloc((size_t)nj + 1, sizeof *tau);
  res = calloc((size_t)nj + 1, sizeof *res);
  u = calloc((size_t)nm + 1, sizeof *u);
  if (!q || !tau || !u || !res) {
    status = EXIT_RUN_FAILED;
    goto done;
  }
  for (int j = 0; j < nj; j++) sinew_joint_range(m, j, NULL, NULL, &q[j]);
  for (int k = 0; k < npose; k++)
    if (cli_joint_angle(m, "--pose", poses[k], q)) goto done;
  for (int k = 0; k < ntorque; k++)
    if (joint_torque_setting(m, torques[k], tau)) goto done;
  sinew_hold_options ho = {.cocontraction = cocontraction, .joint_torque = tau, .dt = dt, .path = cli_vm_path_name()};
  sinew_hold_result hr;
  int rc = sinew_hold(m, q, &ho, u, res, &hr, &err);
  if (rc < 0) {
    cli_print_error(&err);
    goto done;
  }
  if (rc > 0) {
    cli_print_error(&err);
    status = EXIT_RUN_FAILED;
    goto done;
  }
  if (sinew_write_excitation(m, u, out, &err)) {
    cli_print_error(&err);
    status = EXIT_RUN_FAILED;
    goto done;
  }
  // the report: the held state as a data started there has it
  sinew_options so = {.dt = dt, .path = cli_vm_path_name()};
  d = sinew_data_new(m, q, &so, &err);
  if (!d || sinew_reset_held(d, q, u, &err)) {
    cli_print_error(&err);
    status = EXIT_RUN_FAILED;
    goto done;
  }
  FILE* rep = strcmp(out, "-") ? stdout : stderr;
  fprintf(rep, "# %s held at rest: largest residual torque %.3g N m (%d linearised solves), co-contraction %.15g\n",
          sinew_model_title(m), hr.max_residual, hr.iterations, cocontraction);
  fputs("joint,q_deg,external_torque,residual_torque\n", rep);
  for (int j = 0; j < nj; j++)
    fprintf(rep, "%s,%.17g,%.17g,%.6g\n", sinew_model_name(m, SINEW_JOINT, j), q[j] / CLI_DEG,
            tau[j], res[j]);
  fputs("muscle,excitation,force,lce_norm,activation,ia,ii,ib\n", rep);
  const double *f = sinew_outputs(d, SINEW_FORCE), *lce = sinew_outputs(d, SINEW_LCE),
               *act = sinew_outputs(d, SINEW_ACTIVATION), *ia = sinew_outputs(d, SINEW_IA),
               *ii = sinew_outputs(d, SINEW_II), *ib = sinew_outputs(d, SINEW_IB);
  for (int i = 0; i < nm; i++) {
    sinew_muscle_params mp;
    sinew_muscle_get_params(m, i, &mp);
    fprintf(rep, "%s,%.6f,%.6g,%.6f,%.6f,%.4g,%.4g,%.4g\n", sinew_model_name(m, SINEW_MUSCLE, i), u[i], f[i],
            lce[i] / mp.l0, act[i], ia[i], ii[i], ib[i]);
  }
  status = 0;
done:
  sinew_data_free(d);
  sinew_model_free(m);
  free(params);
  free(q);
  free(tau);
  free(u);
  free(res);
  return status;
}
