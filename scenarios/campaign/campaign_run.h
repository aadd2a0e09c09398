/* scenarios/campaign/campaign_run.h — running a campaign and what it records
 * (docs/campaign.md). */
#ifndef FX_CAMPAIGN_RUN_H
#define FX_CAMPAIGN_RUN_H

#include <cjson/cJSON.h>

#include "campaign.h"
#include "cli.h"

typedef struct fx_camp_leg {
    int target;              /* index into the file's list */
    char name[48];
    char dir[1200];          /* the capture's run directory */
    int attempted, captured, capture_ok, removed, recovered;
    char verdict[32];        /* the sweeper's verdict, or not_attempted */
    char error[512];
    fx_leg tr;               /* the transfer's burns (flexode-mission) */
    double fuel_before, fuel_transfer, fuel_after_transfer; /* kg, all modules */
    double dv_deorbit, fuel_deorbit_pred, fuel_need;        /* m/s, kg: the stopping rule */
    double fuel_cap0, fuel_cap1, fuel_capture, fuel_after_capture;
    double dv_recovery, fuel_recovery, fuel_after;
    double dv_target, dv_delivered;     /* m/s */
    double debris_perigee0;             /* m altitude, at the capture's start */
    fx_elements debris_after, sweeper_after;
    double m_debris, m_sweeper0, m_sweeper1; /* kg */
    double dv_debris[3], dp_debris[3], dp_sweeper[3], thrust_impulse[3], p_prop[3]; /* m/s, kg m/s */
    double t_end, wall_s;
} fx_camp_leg;

typedef struct fx_campaign {
    const fx_camp_input *in;
    const fx_cli *cli;       /* quiet, frames, fps, size, video */
    int nmod;
    double isp, dry, fuel0;  /* s, kg, kg (all modules) */
    fx_elements parking, final_orbit;
    fx_camp_leg legs[FX_CAMP_MAX_TARGETS];
    int nlegs, removed, stop_at;
    char stop_reason[32];
    double fuel_left, wall_s;
    fx_leg analytic[FX_CAMP_MAX_TARGETS]; /* flexode-mission's budget for the same list */
    int analytic_removable;
} fx_campaign;

/* Builds every capture once (bad input before anything is written). */
int fx_camp_prepare(fx_campaign *c, const fx_camp_input *in, const fx_cli *cli, fx_err *err);
/* Runs the campaign, captures in out/captures/NN-name/. FX_ENUMERIC when a
 * capture went numerically wrong (the campaign stops there). */
int fx_camp_run(fx_campaign *c, const char *out, fx_err *err);
/* campaign.csv, campaign.json, summary.json (the same object), plots/. */
int fx_camp_write(const fx_campaign *c, const char *out, int run_rc, fx_err *err);
cJSON *fx_camp_json(const fx_campaign *c, int run_rc);

#endif
