/* app/app_study.c — the skeleton of a study (several worlds, one report). */
#include "app_study.h"

#include <ode/ode.h>
#include <stdio.h>

static int setup(fx_study *s, int argc, char **argv, fx_err *err)
{
    const fx_study_def *d = s->def;
    s->cli.prog = d->prog;
    s->cli.purpose = d->purpose;
    s->cli.usage_extra = d->usage_extra;
    s->cli.aliases = d->aliases;
    s->cli.out = d->out_default;
    int rc = fx_cli_parse(&s->cli, argc, argv, d->keys, err);
    if (!rc) rc = d->configure(s, err);
    if (!rc && d->check) rc = d->check(s, err);
    if (rc) return rc;
    /* everything is valid: only now touch the output directory */
    if ((rc = fx_outdir_prepare(s->cli.out, &s->cli.out, err))) return rc;
    return d->prepare ? d->prepare(s, err) : FX_OK;
}

int fx_study_main(const fx_study_def *d, fx_study *s, int argc, char **argv)
{
    fx_err err = {{0}};
    s->def = d;
    dInitODE2(0);
    int rc = setup(s, argc, argv, &err);
    if (rc == 1) { fx_config_free(&s->cfg); dCloseODE(); return 0; } /* --help, --version */
    if (rc) {
        fprintf(stderr, "%s: %s\n", d->prog, err.msg);
        fx_outdir_abort();
        fx_config_free(&s->cfg);
        dCloseODE();
        return fx_exit_status(rc);
    }
    int failed = 0;
    rc = d->run(s, &failed, &err);
    if (rc) fprintf(stderr, "%s: %s\n", d->prog, err.msg);
    if (fx_outdir_finish(&err)) {
        fprintf(stderr, "%s: %s\n", d->prog, err.msg);
        if (!rc) rc = FX_EIO;
    }
    if (!rc && !s->cli.quiet && d->done) d->done(s, fx_outdir_final());
    fx_config_free(&s->cfg);
    dCloseODE();
    if (fx_signal_caught()) return fx_exit_status(FX_EINTR);
    return rc ? (rc == FX_EINPUT ? 1 : fx_exit_status(rc)) : failed ? 1 : 0;
}
