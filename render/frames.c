/* render/frames.c — a run's frame series: frames/frame_%06d.png, encoded by a
 * writer thread, and a movie on request (--video): video.mp4 with ffmpeg
 * when it is installed, otherwise an animated WebP (video.webp, libwebp)
 * encoded frame by frame on the same writer thread, which every browser plays.
 *
 * Design note: PNG encoding costs about as much as drawing, so it runs on a
 * second thread while the simulation steps and draws the next frames. The
 * two share a ring of RD_QUEUE image buffers: the caller renders into the
 * free slot after the queued ones, the writer encodes the oldest and frees it.
 * The caller waits only when every slot is queued (the writer is behind), so
 * memory stays bounded and frames are written in order. llvmpipe starts no
 * threads of its own (LP_NUM_THREADS=0, fx_renderer_create), so the two cores
 * are the stepper+drawer and the writer. PNGs are zlib level 1 with the SUB
 * filter: 2 ms at 640x480 against 7 ms for libpng's default (level 6,
 * adaptive filters) for files a third larger (bench/render). */
#include <dirent.h>
#include <errno.h>
#include <pthread.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <webp/encode.h>
#include <webp/mux.h>

#include "render_int.h"

extern char **environ;

enum { RD_QUEUE = 4 };

struct fx_frames {
    fx_renderer *r;
    char out[512], dir[600];
    int level;          /* zlib level (render.png_level) */
    double fps;
    int png;            /* write frames/frame_%06d.png (--frames, or the mp4 needs them) */
    int mp4;            /* --video with ffmpeg: assemble video.mp4 from the PNGs at close */
    WebPAnimEncoder *anim; /* --video without ffmpeg: video.webp, fed by the writer */
    WebPConfig wcfg;
    double webp_s;      /* s, wall time the writer spent in the WebP encoder */
    long next;          /* number of the next frame drawn */
    pthread_t writer;
    int writer_on;
    pthread_mutex_t mu;
    pthread_cond_t work, space;
    unsigned char *buf[RD_QUEUE];
    long num[RD_QUEUE];
    int head, count;    /* oldest queued slot; queued slots (the writer's included) */
    int stop;
    int werr;           /* first error the writer met (FX_EIO), with its message */
    fx_err wmsg;
};

/* CPU time of the calling thread, s: the encoder's own cost on a shared machine. */
static double thread_cpu(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* Frame k of the movie starts at round(1000 k / fps) ms. */
static int frame_ms(const fx_frames *f, long k) { return (int)(1000.0 * k / f->fps + 0.5); }

static int webp_add(fx_frames *f, int i, fx_err *err)
{
    double t0 = thread_cpu();
    WebPPicture pic;
    if (!WebPPictureInit(&pic)) return fx_errf(err, FX_EIO, "--video: libwebp version mismatch");
    pic.use_argb = 1;
    pic.width = f->r->o.width;
    pic.height = f->r->o.height;
    int ok = WebPPictureImportRGBX(&pic, f->buf[i], 4 * pic.width) &&
             WebPAnimEncoderAdd(f->anim, &pic, frame_ms(f, f->num[i]), &f->wcfg);
    WebPPictureFree(&pic);
    f->webp_s += thread_cpu() - t0;
    if (!ok) return fx_errf(err, FX_EIO, "--video: WebP encoder failed at frame %ld (%s)", f->num[i], WebPAnimEncoderGetError(f->anim));
    return FX_OK;
}

static int encode_slot(fx_frames *f, int i, fx_err *err)
{
    int rc = FX_OK;
    if (f->png) {
        char path[700];
        snprintf(path, sizeof path, "%s/frame_%06ld.png", f->dir, f->num[i]);
        rc = fx_png_write(path, f->buf[i], f->r->o.width, f->r->o.height, f->level, FX_PNG_FILTER_SUB, err);
    }
    if (!rc && f->anim) rc = webp_add(f, i, err);
    return rc;
}

static void *writer_main(void *arg)
{
    fx_frames *f = arg;
    pthread_mutex_lock(&f->mu);
    for (;;) {
        while (f->count == 0 && !f->stop) pthread_cond_wait(&f->work, &f->mu);
        if (f->count == 0) break; /* stop, and nothing left to write */
        int i = f->head;
        pthread_mutex_unlock(&f->mu);
        fx_err e;
        int rc = f->werr ? FX_OK : encode_slot(f, i, &e); /* after an error, drain without writing */
        pthread_mutex_lock(&f->mu);
        if (rc && !f->werr) { f->werr = rc; f->wmsg = e; }
        f->head = (f->head + 1) % RD_QUEUE;
        f->count--;
        pthread_cond_signal(&f->space);
    }
    pthread_mutex_unlock(&f->mu);
    return NULL;
}

/* ffmpeg on PATH? (posix_spawnp would find it too, but we want to say so
 * before trying, and not treat its absence as an error.) */
static int have_ffmpeg(void)
{
    const char *p = getenv("PATH");
    char dir[1024];
    while (p && *p) {
        size_t n = strcspn(p, ":");
        if (n > 0 && n < 900) {
            snprintf(dir, sizeof dir, "%.*s/ffmpeg", (int)n, p);
            if (access(dir, X_OK) == 0) return 1;
        }
        p += n + (p[n] == ':');
    }
    return 0;
}

static int make_dir(const char *d, fx_err *err)
{
    if (mkdir(d, 0777) == 0 || errno == EEXIST) return FX_OK;
    return fx_errf(err, FX_EIO, "%s: cannot create (%s)", d, strerror(errno));
}

/* Frames of an earlier run in the same --out would be taken for this run's
 * (and ffmpeg would append them to the video): remove them. */
static int clear_old_frames(const char *d, fx_err *err)
{
    DIR *dp = opendir(d);
    if (!dp) return fx_errf(err, FX_EIO, "%s: cannot open (%s)", d, strerror(errno));
    struct dirent *e;
    char path[900];
    int rc = FX_OK;
    while ((e = readdir(dp))) {
        if (strncmp(e->d_name, "frame_", 6) != 0) continue;
        snprintf(path, sizeof path, "%s/%s", d, e->d_name);
        if (unlink(path) != 0 && !rc) rc = fx_errf(err, FX_EIO, "%s: cannot remove an old frame (%s)", path, strerror(errno));
    }
    closedir(dp);
    return rc;
}

static int frames_init(fx_frames *f, const char *out_dir, const fx_cli *cli, const fx_config *cfg, fx_err *err)
{
    fx_render_opts o;
    int rc = fx_render_opts_from_config(&o, cfg, cli, err);
    if (rc) return rc;
    snprintf(f->out, sizeof f->out, "%s", out_dir);
    snprintf(f->dir, sizeof f->dir, "%s/frames", out_dir);
    f->level = fx_cfg_i(cfg, "render.png_level");
    f->fps = cli->fps;
    /* FLEXODE_VIDEO=webp picks the WebP movie even where ffmpeg is installed (tests) */
    const char *force = getenv("FLEXODE_VIDEO");
    int webp = cli->video && ((force && !strcmp(force, "webp")) || !have_ffmpeg());
    f->mp4 = cli->video && !webp;
    f->png = cli->png || f->mp4 || !cli->video;
    if (!(f->r = fx_renderer_create(&o, err))) return FX_EINPUT;
    for (int i = 0; i < RD_QUEUE; i++)
        if (!(f->buf[i] = malloc((size_t)o.width * o.height * 4))) return fx_errf(err, FX_ENOMEM, "out of memory");
    if (webp) {
        /* lossy, quality 80, method 1: the encoder's fastest setting that keeps
         * text sharp enough to read; a key frame every 5 s of movie at most so a
         * player can seek; the encoder keeps only the changed rectangle of each frame */
        WebPAnimEncoderOptions ao;
        if (!WebPAnimEncoderOptionsInit(&ao) || !WebPConfigInit(&f->wcfg))
            return fx_errf(err, FX_EIO, "--video: libwebp version mismatch");
        ao.kmax = (int)(5 * f->fps) > 2 ? (int)(5 * f->fps) : 2;
        ao.kmin = ao.kmax - 1; /* between kmin and kmax the encoder tries a key frame too: twice the work */
        f->wcfg.quality = 80;
        f->wcfg.method = 0;
        if (!(f->anim = WebPAnimEncoderNew(o.width, o.height, &ao))) return fx_errf(err, FX_ENOMEM, "--video: cannot start the WebP encoder");
    }
    struct stat st;
    if (f->png && (rc = make_dir(f->dir, err))) return rc;
    if (stat(f->dir, &st) == 0 && (rc = clear_old_frames(f->dir, err))) return rc;
    pthread_mutex_init(&f->mu, NULL);
    pthread_cond_init(&f->work, NULL);
    pthread_cond_init(&f->space, NULL);
    if (pthread_create(&f->writer, NULL, writer_main, f)) return fx_errf(err, FX_EIO, "renderer: cannot start the PNG writer thread");
    f->writer_on = 1;
    return FX_OK;
}

static void frames_free(fx_frames *f)
{
    if (f->writer_on) {
        pthread_mutex_lock(&f->mu);
        f->stop = 1;
        pthread_cond_signal(&f->work);
        pthread_mutex_unlock(&f->mu);
        pthread_join(f->writer, NULL);
        pthread_cond_destroy(&f->work);
        pthread_cond_destroy(&f->space);
        pthread_mutex_destroy(&f->mu);
    }
    for (int i = 0; i < RD_QUEUE; i++) free(f->buf[i]);
    if (f->anim) WebPAnimEncoderDelete(f->anim);
    fx_renderer_destroy(f->r);
    free(f);
}

fx_frames *fx_frames_open(const char *out_dir, const fx_cli *cli, const fx_config *cfg, fx_err *err)
{
    fx_frames *f = calloc(1, sizeof *f);
    if (!f) { fx_errf(err, FX_ENOMEM, "out of memory"); return NULL; }
    if (frames_init(f, out_dir, cli, cfg, err)) {
        frames_free(f);
        return NULL;
    }
    return f;
}

int fx_frames_check(const fx_config *cfg, const fx_cli *cli, const fx_world *w, fx_err *err)
{
    fx_render_opts o;
    int rc = fx_render_opts_from_config(&o, cfg, cli, err);
    if (rc) return rc;
    const fx_param_def *d = fx_config_def(cfg, "render.follow");
    int follow_set = d && strcmp(cfg->vals[d - cfg->defs].origin, "default") != 0;
    if ((o.camera == FX_CAM_FOLLOW || follow_set) && !fx_world_find_body(w, o.follow))
        return fx_errf(err, FX_EINPUT, "render.follow = %s: no body of that name", o.follow);
    return FX_OK;
}

int fx_frames_write(fx_frames *f, const fx_world *w, const char *const *lines, int nlines, fx_err *err)
{
    pthread_mutex_lock(&f->mu);
    while (f->count == RD_QUEUE && !f->werr) pthread_cond_wait(&f->space, &f->mu);
    int werr = f->werr, i = (f->head + f->count) % RD_QUEUE;
    if (werr && err) *err = f->wmsg;
    pthread_mutex_unlock(&f->mu);
    if (werr) return werr;
    fx_renderer_track(f->r, w);
    int rc = fx_renderer_draw(f->r, w, lines, nlines, f->buf[i], err);
    if (rc) return rc;
    pthread_mutex_lock(&f->mu);
    f->num[i] = f->next++;
    f->count++;
    pthread_cond_signal(&f->work);
    pthread_mutex_unlock(&f->mu);
    return FX_OK;
}


static int run_ffmpeg(const fx_frames *f, const char *tmp, fx_err *err)
{
    char rate[32], in[700];
    snprintf(rate, sizeof rate, "%g", f->fps);
    snprintf(in, sizeof in, "%s/frame_%%06d.png", f->dir);
    /* even sizes for yuv420p; -nostdin so a run in the background never stops */
    char *argv[] = {"ffmpeg", "-nostdin", "-hide_banner", "-loglevel", "error", "-y", "-framerate", rate, "-i", in,
                    "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-pix_fmt", "yuv420p", "-crf", "20",
                    "-movflags", "+faststart", "-f", "mp4", (char *)tmp, NULL};
    pid_t pid;
    int st = 0;
    if (posix_spawnp(&pid, "ffmpeg", NULL, NULL, argv, environ) != 0)
        return fx_errf(err, FX_EIO, "--video: cannot start ffmpeg (%s)", strerror(errno));
    if (waitpid(pid, &st, 0) < 0 || !WIFEXITED(st) || WEXITSTATUS(st) != 0)
        return fx_errf(err, FX_EIO, "--video: ffmpeg failed (status %d); frames are in %s/", WEXITSTATUS(st), f->dir);
    return FX_OK;
}

/* The WebP movie: the last frame lasts one frame period; written to a
 * temporary name and renamed, so a video.webp is always whole. */
static int finish_webp(fx_frames *f, int quiet, fx_err *err)
{
    if (f->next == 0) return FX_OK;
    double t0 = thread_cpu();
    char path[600], tmp[620];
    snprintf(path, sizeof path, "%s/video.webp", f->out);
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    WebPData data;
    WebPDataInit(&data);
    if (!WebPAnimEncoderAdd(f->anim, NULL, frame_ms(f, f->next), NULL) || !WebPAnimEncoderAssemble(f->anim, &data))
        return fx_errf(err, FX_EIO, "--video: WebP assembly failed (%s)", WebPAnimEncoderGetError(f->anim));
    FILE *o = fopen(tmp, "wb");
    int rc = FX_OK;
    if (!o || fwrite(data.bytes, 1, data.size, o) != data.size) rc = fx_errf(err, FX_EIO, "%s: cannot write (%s)", tmp, strerror(errno));
    if (o && fclose(o) != 0 && !rc) rc = fx_errf(err, FX_EIO, "%s: cannot write (%s)", tmp, strerror(errno));
    if (!rc && rename(tmp, path) != 0) rc = fx_errf(err, FX_EIO, "%s: cannot rename into place (%s)", path, strerror(errno));
    if (rc) remove(tmp);
    else if (!quiet)
        fprintf(stderr, "--video: wrote %s (%ld frames at %g fps, %.1f MB, %.1f s of CPU in the WebP encoder; "
                        "ffmpeg is not installed, so no video.mp4)\n",
                path, f->next, f->fps, data.size / 1e6, f->webp_s + thread_cpu() - t0);
    WebPDataClear(&data);
    return rc;
}

static int make_video(const fx_frames *f, int quiet, fx_err *err)
{
    char tmp[620], mp4[600];
    snprintf(mp4, sizeof mp4, "%s/video.mp4", f->out);
    if (f->next == 0) return FX_OK;
    snprintf(tmp, sizeof tmp, "%s.tmp", mp4);
    int rc = run_ffmpeg(f, tmp, err);
    if (rc == FX_OK && rename(tmp, mp4) != 0) rc = fx_errf(err, FX_EIO, "%s: cannot rename into place (%s)", mp4, strerror(errno));
    if (rc) remove(tmp);
    else if (!quiet) fprintf(stderr, "--video: wrote %s (%ld frames at %g fps)\n", mp4, f->next, f->fps);
    return rc;
}

int fx_frames_close(fx_frames *f, int video, int quiet, fx_err *err)
{
    if (!f) return FX_OK;
    pthread_mutex_lock(&f->mu);
    f->stop = 1;
    pthread_cond_signal(&f->work);
    pthread_mutex_unlock(&f->mu);
    pthread_join(f->writer, NULL);
    f->writer_on = 0;
    int rc = f->werr;
    if (rc && err) *err = f->wmsg;
    if (!rc && video && f->anim) rc = finish_webp(f, quiet, err);
    else if (!rc && video && f->mp4) rc = make_video(f, quiet, err);
    pthread_cond_destroy(&f->work);
    pthread_cond_destroy(&f->space);
    pthread_mutex_destroy(&f->mu);
    frames_free(f);
    return rc;
}
