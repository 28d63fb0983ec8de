/* The C ABI end to end, as a firmware test harness uses it: configure the
 * S2 Table 2.1 radar, stream a frame of four paths (three static, one
 * moving, one off a range-bin centre) chirp by chirp with thermal noise,
 * run a range FFT and CA-CFAR per chirp and a range-Doppler map with a 2-D
 * CFAR through the library, and check the detections against the paths'
 * true range and Doppler bins. Then bad input: NaN, null pointers, zero
 * and wrong sizes, each with its status code and message.
 *
 * Plain asserts; exits 0 on success and prints a summary line. Built and
 * run by ffi/tests/c_program.rs. */

#undef NDEBUG
#include <assert.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "beatsim.h"

#define NS 256     /* samples per chirp (S2 Table 2.1) */
#define CHIRPS 32  /* chirps per frame */
#define NUM_PATHS 4

#define CHECK_OK(call)                                                        \
    do {                                                                      \
        int32_t status_ = (call);                                             \
        if (status_ != BEATSIM_OK) {                                          \
            fprintf(stderr, "%s:%d: %s returned %d (%s): %s\n", __FILE__,     \
                    __LINE__, #call, (int)status_,                            \
                    beatsim_status_message(status_),                          \
                    beatsim_last_error_message());                            \
            abort();                                                          \
        }                                                                     \
    } while (0)

static void expect_status(int32_t got, int32_t want, const char *what,
                          const char *message_part) {
    if (got != want) {
        fprintf(stderr, "%s: status %d (%s), expected %d (%s)\n", what,
                (int)got, beatsim_status_message(got), (int)want,
                beatsim_status_message(want));
        abort();
    }
    if (message_part != NULL &&
        strstr(beatsim_last_error_message(), message_part) == NULL) {
        fprintf(stderr, "%s: message \"%s\" does not mention \"%s\"\n", what,
                beatsim_last_error_message(), message_part);
        abort();
    }
}

static long nearest(double x) { return (long)floor(x + 0.5); }

static void check_version(void) {
    char expected[32];
    snprintf(expected, sizeof expected, "%u.%u.%u",
             (unsigned)BEATSIM_VERSION_MAJOR, (unsigned)BEATSIM_VERSION_MINOR,
             (unsigned)BEATSIM_VERSION_PATCH);
    assert(strcmp(beatsim_version(), expected) == 0);
    assert(beatsim_version_major() == BEATSIM_VERSION_MAJOR);
    assert(beatsim_version_minor() == BEATSIM_VERSION_MINOR);
    assert(beatsim_version_patch() == BEATSIM_VERSION_PATCH);
}

/* The frame: range FFT + CA-CFAR on every chirp, then a range-Doppler map
 * and a 2-D CFAR. Returns the number of per-chirp detections checked. */
static int detect_frame(void) {
    BeatsimRadarSpec spec;
    CHECK_OK(beatsim_radar_spec_s2_table_2_1(&spec));
    BeatsimConfig *config = NULL;
    CHECK_OK(beatsim_config_new(&spec, &config));
    assert(config != NULL);
    BeatsimFigures fig;
    CHECK_OK(beatsim_config_figures(config, &fig));
    assert(fig.raw_chirps == CHIRPS && fig.raw_channels == 1);
    assert(fig.samples_per_chirp == NS && fig.chirp_len == NS);
    assert(fabs(fig.range_resolution_m - 0.075) < 1e-12);
    assert(fabs(fig.max_range_m - 19.2) < 1e-9);

    /* Four paths 10 to 50 dB above the per-bin noise; one moving at
     * exactly -5 Doppler bins, one 0.47 bin off a range-bin centre. */
    const double dr = fig.range_resolution_m;
    const double dv = fig.velocity_resolution_mps;
    BeatsimPath paths[NUM_PATHS] = {
        {20.0 * dr, 0.0, 1e-4, 0.0, 0.0, 0.0},
        {70.8 * dr, 0.0, 0.0, 5e-5, 0.3, 0.0},
        {155.47 * dr, 0.0, -2e-5, 1e-5, -0.4, 0.1},
        {106.25 * dr, -5.0 * dv, 3e-5, 0.0, 0.0, 0.0},
    };
    /* The range FFT bin of a path is its beat frequency 2μR/c + 2v/λ over
     * the bin spacing fs/Ns: the moving path's Doppler term is -0.14 bin,
     * its range migration over the frame -0.16 bin, both kept clear of a
     * bin edge. */
    const double bin_hz = spec.sample_rate_hz / NS;
    long range_bin[NUM_PATHS], doppler_bin[NUM_PATHS];
    for (int p = 0; p < NUM_PATHS; p++) {
        double beat_hz = 2.0 * fig.slope_hz_per_s * paths[p].range_m /
                             spec.wave_speed_mps +
                         2.0 * paths[p].range_rate_mps / fig.wavelength_m;
        range_bin[p] = nearest(beat_hz / bin_hz);
        assert(range_bin[p] == nearest(paths[p].range_m / dr));
        /* A positive range rate is a positive slow-time frequency 2v/λ. */
        long d = nearest(paths[p].range_rate_mps / dv);
        doppler_bin[p] = ((d % CHIRPS) + CHIRPS) % CHIRPS;
    }
    assert(doppler_bin[3] == CHIRPS - 5);

    BeatsimStream *stream = NULL;
    CHECK_OK(beatsim_stream_new(config, paths, NUM_PATHS,
                                BEATSIM_OUT_OF_BAND_REJECT, &stream));
    /* The stream holds its own copy: the configuration may go now. */
    beatsim_config_free(config);
    CHECK_OK(beatsim_stream_enable_noise(stream, 2024, 0));
    size_t chirp_len = 0, remaining = 0;
    CHECK_OK(beatsim_stream_chirp_len(stream, &chirp_len));
    CHECK_OK(beatsim_stream_remaining(stream, &remaining));
    assert(chirp_len == NS && remaining == CHIRPS);

    /* Range processing: a periodic Blackman-Harris window (-92 dB
     * sidelobes, main lobe ±4 bins), so an off-centre path leaks nothing
     * above the noise. */
    static float window[NS];
    CHECK_OK(beatsim_window(BEATSIM_WINDOW_BLACKMAN_HARRIS, BEATSIM_PERIODIC,
                            0, 0.0, window, NS));
    BeatsimCfar1d cfar = {0};
    cfar.kind = BEATSIM_CFAR_CA;
    cfar.window.guard = 4;
    cfar.window.train = 16;
    cfar.window.edge = BEATSIM_EDGE_TRUNCATED;
    cfar.false_alarm_probability = 1e-6;
    cfar.input_law = BEATSIM_CFAR_SQUARE_LAW;
    cfar.looks = 1;
    cfar.peak_half = 4;
    size_t scratch_len = 0, table_len = 0;
    CHECK_OK(beatsim_cfar1d_scratch_len(&cfar, NS, &scratch_len));
    CHECK_OK(beatsim_cfar1d_edge_table_len(&cfar, &table_len));
    /* CA with a truncated window: 2(len + 1) sums plus the edge table. */
    assert(table_len > 0 && scratch_len == 2 * (NS + 1) + table_len);
    double *scratch = malloc(scratch_len * sizeof *scratch);
    assert(scratch != NULL);

    static float adc[2 * NS];
    static float spectra[CHIRPS][2 * NS]; /* range spectra of every chirp */
    static float power[NS];
    int checked = 0;
    for (;;) {
        uint32_t chirp = 0;
        int32_t status = beatsim_stream_next_chirp(stream, adc, NS, &chirp);
        if (status == BEATSIM_END_OF_FRAME) break;
        CHECK_OK(status);
        for (int n = 0; n < NS; n++) {
            spectra[chirp][2 * n] = adc[2 * n] * window[n];
            spectra[chirp][2 * n + 1] = adc[2 * n + 1] * window[n];
        }
        CHECK_OK(beatsim_fft(spectra[chirp], NS, BEATSIM_FFT_FORWARD));
        for (int k = 0; k < NS; k++) {
            float re = spectra[chirp][2 * k], im = spectra[chirp][2 * k + 1];
            power[k] = re * re + im * im;
        }
        BeatsimDetection hits[8];
        size_t written = 0, total = 0;
        CHECK_OK(beatsim_cfar1d_detect(&cfar, power, NS, scratch, scratch_len,
                                       hits, 8, &written, &total));
        if (total != NUM_PATHS || written != NUM_PATHS) {
            fprintf(stderr, "chirp %u: %zu detections, expected %d\n",
                    (unsigned)chirp, total, NUM_PATHS);
            abort();
        }
        /* Detections come in index order; so do the sorted true bins. */
        const long sorted[NUM_PATHS] = {range_bin[0], range_bin[1],
                                        range_bin[3], range_bin[2]};
        for (int i = 0; i < NUM_PATHS; i++) {
            assert(hits[i].i0 == 0);
            if ((long)hits[i].i1 != sorted[i]) {
                fprintf(stderr, "chirp %u: detection %d at bin %zu, expected %ld\n",
                        (unsigned)chirp, i, hits[i].i1, sorted[i]);
                abort();
            }
            assert(hits[i].cut_power > hits[i].threshold_power);
            assert(hits[i].snr_db > 10.0f);
            checked++;
        }
        unsigned char mask[NS];
        size_t count = 0;
        CHECK_OK(beatsim_cfar1d_detect_mask(&cfar, power, NS, scratch,
                                            scratch_len, mask, &count));
        assert(count == NUM_PATHS);
        for (int i = 0; i < NUM_PATHS; i++) assert(mask[sorted[i]] == 1);
    }
    CHECK_OK(beatsim_stream_remaining(stream, &remaining));
    assert(remaining == 0);
    /* Past the end: still END_OF_FRAME, nothing written. */
    adc[0] = 12345.0f;
    assert(beatsim_stream_next_chirp(stream, adc, NS, NULL) ==
           BEATSIM_END_OF_FRAME);
    assert(adc[0] == 12345.0f);
    BeatsimStreamReport report;
    CHECK_OK(beatsim_stream_report(stream, &report));
    assert(report.skipped_paths == 0);
    beatsim_stream_free(stream);
    free(scratch);

    /* Doppler processing: a 32-point FFT along slow time per range bin
     * (rectangular window: the moving path sits on a Doppler-bin centre),
     * then a 2-D CA-CFAR on the Doppler × range power map. */
    static float slow[2 * CHIRPS];
    static float map[CHIRPS * NS];
    for (int k = 0; k < NS; k++) {
        for (int l = 0; l < CHIRPS; l++) {
            slow[2 * l] = spectra[l][2 * k];
            slow[2 * l + 1] = spectra[l][2 * k + 1];
        }
        CHECK_OK(beatsim_fft(slow, CHIRPS, BEATSIM_FFT_FORWARD));
        for (int l = 0; l < CHIRPS; l++)
            map[l * NS + k] = slow[2 * l] * slow[2 * l] +
                              slow[2 * l + 1] * slow[2 * l + 1];
    }
    BeatsimCfar2d cfar2 = {0};
    cfar2.kind = BEATSIM_CFAR_CA;
    cfar2.windows[0].guard = 1;
    cfar2.windows[0].train = 4;
    cfar2.windows[0].edge = BEATSIM_EDGE_CYCLIC;
    cfar2.windows[1].guard = 4;
    cfar2.windows[1].train = 8;
    cfar2.windows[1].edge = BEATSIM_EDGE_TRUNCATED;
    cfar2.false_alarm_probability = 1e-6;
    cfar2.input_law = BEATSIM_CFAR_SQUARE_LAW;
    cfar2.looks = 1;
    cfar2.split_axis = 1;
    cfar2.peak_half[0] = 1;
    cfar2.peak_half[1] = 4;
    size_t scratch2_len = 0;
    CHECK_OK(beatsim_cfar2d_scratch_len(&cfar2, CHIRPS, NS, &scratch2_len));
    double *scratch2 = malloc(scratch2_len * sizeof *scratch2);
    assert(scratch2 != NULL);
    BeatsimDetection hits2[8];
    size_t written = 0, total = 0;
    CHECK_OK(beatsim_cfar2d_detect(&cfar2, map, CHIRPS, NS, scratch2,
                                   scratch2_len, hits2, 8, &written, &total));
    assert(total == NUM_PATHS && written == NUM_PATHS);
    for (int p = 0; p < NUM_PATHS; p++) {
        int found = 0;
        for (size_t i = 0; i < written; i++)
            found |= (long)hits2[i].i0 == doppler_bin[p] &&
                     (long)hits2[i].i1 == range_bin[p];
        if (!found) {
            fprintf(stderr, "path %d (Doppler %ld, range %ld) not detected\n",
                    p, doppler_bin[p], range_bin[p]);
            abort();
        }
    }
    free(scratch2);
    return checked;
}

/* Bad input: each error has its code, a message naming the parameter, and
 * leaves out-handles NULL. Returns the number of cases. */
static int bad_input(void) {
    int cases = 0;
    BeatsimRadarSpec spec;
    CHECK_OK(beatsim_radar_spec_s2_table_2_1(&spec));
    BeatsimConfig *config = (BeatsimConfig *)&spec; /* must be reset */

    BeatsimRadarSpec nan_rate = spec;
    nan_rate.sample_rate_hz = NAN;
    expect_status(beatsim_config_new(&nan_rate, &config),
                  BEATSIM_ERR_NOT_FINITE, "NaN sample rate", "sample_rate_hz");
    assert(config == NULL);
    cases++;

    BeatsimRadarSpec no_samples = spec;
    no_samples.samples_per_chirp = 0;
    expect_status(beatsim_config_new(&no_samples, &config),
                  BEATSIM_ERR_ZERO_SIZE, "zero samples", "samples_per_chirp");
    cases++;

    BeatsimRadarSpec short_interval = spec;
    short_interval.chirp_interval_s = 100e-6;
    expect_status(beatsim_config_new(&short_interval, &config),
                  BEATSIM_ERR_INCONSISTENT, "Tp < Tc", "chirp");
    cases++;

    BeatsimRadarSpec bad_mimo = spec;
    bad_mimo.mimo = 42;
    expect_status(beatsim_config_new(&bad_mimo, &config),
                  BEATSIM_ERR_INVALID_VALUE, "unknown MIMO scheme", "mimo");
    cases++;

    expect_status(beatsim_config_new(NULL, &config), BEATSIM_ERR_NULL_POINTER,
                  "null spec", "spec");
    expect_status(beatsim_config_new(&spec, NULL), BEATSIM_ERR_NULL_POINTER,
                  "null out", "out");
    expect_status(beatsim_radar_spec_s2_table_2_1(NULL),
                  BEATSIM_ERR_NULL_POINTER, "null spec to fill", NULL);
    expect_status(beatsim_config_figures(NULL, NULL), BEATSIM_ERR_NULL_POINTER,
                  "null figures", NULL);
    cases += 4;
    beatsim_config_free(NULL); /* a no-op */
    beatsim_stream_free(NULL);

    CHECK_OK(beatsim_config_new(&spec, &config));
    BeatsimStream *stream = (BeatsimStream *)&spec;
    BeatsimPath nan_path = {NAN, 0.0, 1e-3, 0.0, 0.0, 0.0};
    expect_status(beatsim_stream_new(config, &nan_path, 1,
                                      BEATSIM_OUT_OF_BAND_REJECT, &stream),
                  BEATSIM_ERR_NOT_FINITE, "NaN range", "paths[0]");
    assert(stream == NULL);
    BeatsimPath far = {30.0, 0.0, 1e-3, 0.0, 0.0, 0.0}; /* beyond 19.2 m */
    expect_status(beatsim_stream_new(config, &far, 1,
                                      BEATSIM_OUT_OF_BAND_REJECT, &stream),
                  BEATSIM_ERR_OUT_OF_BAND, "out of band", "beat frequency");
    expect_status(beatsim_stream_new(config, NULL, 3,
                                      BEATSIM_OUT_OF_BAND_REJECT, &stream),
                  BEATSIM_ERR_NULL_POINTER, "null paths", "paths");
    expect_status(beatsim_stream_new(config, &far, 1, 9, &stream),
                  BEATSIM_ERR_INVALID_VALUE, "bad policy", "out_of_band");
    cases += 4;

    /* Skipping the out-of-band path instead: a valid stream. */
    CHECK_OK(beatsim_stream_new(config, &far, 1, BEATSIM_OUT_OF_BAND_SKIP,
                                &stream));
    BeatsimStreamReport report;
    CHECK_OK(beatsim_stream_report(stream, &report));
    assert(report.skipped_paths == 1);
    static float buf[2 * NS];
    expect_status(beatsim_stream_next_chirp(stream, buf, NS - 1, NULL),
                  BEATSIM_ERR_BUFFER_SIZE, "short chirp buffer", "255");
    expect_status(beatsim_stream_next_chirp(stream, buf, 0, NULL),
                  BEATSIM_ERR_ZERO_SIZE, "empty chirp buffer", NULL);
    expect_status(beatsim_stream_next_chirp(stream, NULL, NS, NULL),
                  BEATSIM_ERR_NULL_POINTER, "null chirp buffer", "out");
    expect_status(beatsim_stream_next_chirp(NULL, buf, NS, NULL),
                  BEATSIM_ERR_NULL_POINTER, "null stream", "stream");
    CHECK_OK(beatsim_stream_next_chirp(stream, buf, NS, NULL));
    /* Skipped path and no noise: the chirp is all zeros. */
    for (int i = 0; i < 2 * NS; i++) assert(buf[i] == 0.0f);
    expect_status(beatsim_stream_enable_noise(stream, 1, 0),
                  BEATSIM_ERR_INVALID_STATE, "noise after a chirp", "before");
    cases += 5;
    beatsim_stream_free(stream);
    beatsim_config_free(config);

    expect_status(beatsim_fft(buf, 0, BEATSIM_FFT_FORWARD),
                  BEATSIM_ERR_ZERO_SIZE, "empty FFT", NULL);
    expect_status(beatsim_fft(buf, 100, BEATSIM_FFT_FORWARD),
                  BEATSIM_ERR_UNSUPPORTED, "FFT of 100", "100");
    expect_status(beatsim_fft(NULL, 64, BEATSIM_FFT_FORWARD),
                  BEATSIM_ERR_NULL_POINTER, "null FFT data", "data");
    expect_status(beatsim_fft(buf, 64, 5), BEATSIM_ERR_INVALID_VALUE,
                  "bad FFT direction", "direction");
    expect_status(beatsim_window(BEATSIM_WINDOW_HANN, BEATSIM_SYMMETRIC, 0,
                                 0.0, NULL, 8),
                  BEATSIM_ERR_NULL_POINTER, "null window", NULL);
    expect_status(beatsim_window(BEATSIM_WINDOW_TAYLOR, BEATSIM_SYMMETRIC, 4,
                                 NAN, buf, 8),
                  BEATSIM_ERR_NOT_FINITE, "NaN sidelobe level", NULL);
    expect_status(beatsim_add_noise(1, 0, NAN, buf, 8), BEATSIM_ERR_NOT_FINITE,
                  "NaN noise variance", "variance");
    expect_status(beatsim_add_noise(1, 0, -1.0, buf, 8),
                  BEATSIM_ERR_INVALID_VALUE, "negative noise variance",
                  "variance");
    cases += 8;

    BeatsimCfar1d cfar = {0};
    cfar.kind = BEATSIM_CFAR_CA;
    cfar.window.guard = 1;
    cfar.window.train = 8;
    cfar.window.edge = BEATSIM_EDGE_SKIP;
    cfar.false_alarm_probability = 1e-4;
    cfar.looks = 1;
    size_t len = 0;
    CHECK_OK(beatsim_cfar1d_scratch_len(&cfar, 64, &len));
    double scratch[512];
    assert(len <= 512);
    float profile[64];
    for (int i = 0; i < 64; i++) profile[i] = 1.0f;
    profile[17] = NAN;
    size_t total = 0;
    expect_status(beatsim_cfar1d_detect(&cfar, profile, 64, scratch, len, NULL,
                                        0, NULL, &total),
                  BEATSIM_ERR_INVALID_VALUE, "NaN cell", "17");
    profile[17] = 1.0f;
    expect_status(beatsim_cfar1d_detect(&cfar, profile, 64, scratch, len - 1,
                                        NULL, 0, NULL, &total),
                  BEATSIM_ERR_BUFFER_SIZE, "short scratch", NULL);
    expect_status(beatsim_cfar1d_detect(&cfar, profile, 8, scratch, len, NULL,
                                        0, NULL, &total),
                  BEATSIM_ERR_INCONSISTENT, "window longer than profile", NULL);
    expect_status(beatsim_cfar1d_detect(&cfar, profile, 0, scratch, len, NULL,
                                        0, NULL, &total),
                  BEATSIM_ERR_ZERO_SIZE, "empty profile", NULL);
    cfar.false_alarm_probability = NAN;
    expect_status(beatsim_cfar1d_scratch_len(&cfar, 64, &len),
                  BEATSIM_ERR_NOT_FINITE, "NaN false-alarm probability",
                  "false_alarm_probability");
    cfar.false_alarm_probability = 1e-4;
    cfar.looks = 0;
    expect_status(beatsim_cfar1d_scratch_len(&cfar, 64, &len),
                  BEATSIM_ERR_INVALID_VALUE, "zero looks", "looks");
    cases += 6;

    for (int32_t code = BEATSIM_ERR_INTERNAL; code <= BEATSIM_END_OF_FRAME;
         code++)
        assert(strlen(beatsim_status_message(code)) > 0);
    assert(strcmp(beatsim_status_message(-999), "unknown status code") == 0);
    return cases;
}

int main(void) {
    check_version();
    int detections = detect_frame();
    int cases = bad_input();
    printf("test_beatsim: beatsim %s, %d per-chirp detections at the true "
           "range bins, 4 range-Doppler detections, %d bad-input cases: ok\n",
           beatsim_version(), detections, cases);
    return 0;
}
