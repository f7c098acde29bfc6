#!/usr/bin/python3
"""tests/sweep/test_sweep_aggregate.py - scripts/sweep_*.py on synthetic records (no GPU): the plan
(keys, dedup, command lines), a run's summary over its trace (warm-up, empty masks, flicker,
recover_frames), pooling over seeds (means, sd, pooled medians and quartiles of the milliseconds),
the CSV round trip and the targets' arithmetic. Values are chosen so that each rule gives a
different number than its obvious mistakes (mean over all frames, -1 averaged in, mean of medians).
"""
import math
import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
import sweep_aggregate as agg  # noqa: E402
import sweep_plan as plan  # noqa: E402
import sweep_targets as targets  # noqa: E402


def frame(f, smape, contact_pixels=10, bias_contact=-0.2, flicker=0.1, **kw):
    fr = dict(frame=f, smape=smape, relmse=2 * smape, bias=-smape / 10, smape_contact=smape * 3,
              bias_contact=bias_contact, contact_pixels=contact_pixels, smape_glossy=-1.0, bias_glossy=-1.0,
              glossy_pixels=0, flicker=flicker if f > 0 else -1.0, smape_young=-1.0, young_pixels=0,
              smape_changed=smape, bias_changed=0.0, changed_pixels=5, frame_ms=10.0)
    fr.update(kw)
    return fr


def record(smapes, warmup=2, frame_ms=(10.0, 12.0), seed=1, **kw):
    return dict(warmup=warmup, seed=seed, vpls=4096, device="fake", rpp_traced=1.0, seconds=1.0,
                frame_ms=list(frame_ms), pass_ms={p: [1.0, 3.0] for p in plan.PASSES},
                trace=dict(reference_samples=16, frames=[frame(f, s, **kw) for f, s in enumerate(smapes)],
                           age=[dict(age=1, smape=0.5, bias=0.0, pixels=10), dict(age=2, smape=0.2, bias=0.0, pixels=30)]))


def run(**kw):
    r = dict(part="main", scene="contact", method="hybrid", variant="default", visibility="reuse", rpp=1.0,
             normalization="inv_m", bias_correction="off", neighbors=4, vpls=None, width=8, height=8, frames=6,
             warmup=2, trace=16, seed=1)
    r.update(kw)
    return r


class PlanTest(unittest.TestCase):
    def test_every_mode_builds_unique_runs(self):
        for mode in plan.MODES:
            runs = plan.plan(mode)
            keys = [plan.config_key(r) for r in runs]
            self.assertEqual(len(keys), len(set(keys)), mode)
            self.assertTrue(any(r["part"] == "scaling" for r in runs), mode)
            timing = [r for r in runs if r["part"] == "timing"]
            self.assertEqual({r["method"] for r in timing} >= {"geometric", "hybrid"}, True, mode)
            # interleaved: consecutive timing runs change the method, not the repeat
            self.assertNotEqual(timing[0]["method"], timing[1]["method"], mode)

    def test_quick_covers_the_issue(self):
        runs = [r for r in plan.plan("quick") if r["part"] == "main"]
        contact = [r for r in runs if r["scene"] == "contact"]
        for m in plan.METHODS:
            self.assertEqual({(r["visibility"], r["rpp"]) for r in contact if r["method"] == m and r["variant"] == "default"
                              and r["normalization"] == "inv_m" and r["bias_correction"] == "off"}, set(plan.VIS_ALL), m)
        self.assertTrue(any(r["scene"] == "animated" and r["variant"] == "no-lambda" for r in runs))

    def test_key_ignores_dict_order_but_not_values(self):
        a = run()
        b = dict(reversed(list(a.items())))
        self.assertEqual(plan.config_key(a), plan.config_key(b))
        self.assertNotEqual(plan.config_key(a), plan.config_key(run(seed=2)))

    def test_sample_args(self):
        a = plan.sample_args(run(visibility="none", variant="no-lambda", rpp=1.25, vpls=1000), "/c")
        self.assertIn("--no-visibility-reuse", a)
        self.assertEqual(a[a.index("--moving-light-lambda") + 1], "0")
        self.assertEqual(a[a.index("--rpp") + 1], "1.25")
        self.assertEqual(a[a.index("--trace-reference") + 1], "16")
        self.assertEqual(a[a.index("--vpls") + 1], "1000")
        self.assertNotIn("--trace-reference", plan.sample_args(run(trace=0), "/c"))

    def test_variants_only_with_their_methods(self):
        for r in plan.plan("full"):
            self.assertIn(r["method"], plan.VARIANTS[r["variant"]][1])


class SummaryTest(unittest.TestCase):
    def test_warmup_frames_left_out(self):
        s = agg.run_summary(record([0.9, 0.7, 0.3, 0.2, 0.2, 0.1]))
        self.assertAlmostEqual(s["smape"], 0.2)  # frames 2..5, not 0.4 over all six
        self.assertAlmostEqual(s["relmse"], 0.4)
        self.assertAlmostEqual(s["bias"], -0.02)

    def test_empty_masks_and_flicker(self):
        s = agg.run_summary(record([0.5, 0.5, 0.5, 0.5], warmup=0))
        self.assertIsNone(s["smape_glossy"])  # -1 with no glossy pixels is not averaged in
        self.assertIsNone(s["bias_glossy"])
        self.assertAlmostEqual(s["flicker"], 0.1)  # frame 0's -1 left out
        self.assertAlmostEqual(s["bias_contact"], -0.2)

    def test_mask_empty_in_some_frames(self):
        rec = record([0.5] * 4, warmup=0)
        rec["trace"]["frames"][1].update(contact_pixels=0, bias_contact=-1.0)
        self.assertAlmostEqual(agg.run_summary(rec)["bias_contact"], -0.2)

    def test_recover_frames(self):
        # steady = mean of the last 6/4 -> 1 frame = 0.2; first frame <= 0.22 is frame 3
        self.assertEqual(agg.recover_frames([0.9, 0.5, 0.3, 0.21, 0.25, 0.2]), 3)
        self.assertEqual(agg.recover_frames([0.2]), 0)

    def test_record_without_trace_or_with_nan(self):
        rec = record([0.5, 0.5])
        del rec["trace"]
        with self.assertRaises(agg.RecordError):
            agg.run_summary(rec)
        bad = record([0.5, float("nan"), 0.5], warmup=0)
        with self.assertRaises(agg.RecordError):
            agg.run_summary(bad)


class PoolingTest(unittest.TestCase):
    def test_seeds_pooled(self):
        pairs = [(run(seed=1), record([0.4] * 4, warmup=0, frame_ms=(10.0, 10.0, 10.0))),
                 (run(seed=2), record([0.2] * 4, warmup=0, frame_ms=(20.0,))),
                 (run(seed=3), record([0.3] * 4, warmup=0, frame_ms=(30.0, 30.0)))]
        rows = agg.config_rows(pairs)
        self.assertEqual(len(rows), 1)
        r = rows[0]
        self.assertEqual(r["seeds"], 3)
        self.assertAlmostEqual(r["smape"], 0.3)
        self.assertAlmostEqual(r["smape_sd"], 0.1)
        # pooled frames 10,10,10,20,30,30: median 15 (the mean of the seeds' medians would be 20)
        self.assertAlmostEqual(r["ms_frame"], 15.0)
        self.assertAlmostEqual(r["ms_frame_p25"], 10.0)
        self.assertAlmostEqual(r["ms_frame_p75"], 27.5)
        self.assertAlmostEqual(r["ms_frame_seed_sd"], 10.0)
        self.assertAlmostEqual(r["ms_spatial"], 2.0)
        self.assertIsNone(r["smape_glossy"])

    def test_smape_lit_over_every_seed_or_none(self):
        # Seed 1's record has smape_lit (0.3 where lit_pixels > 0), seed 2's is older and lacks it:
        # the row must not read seed 1's value as the configuration's.
        r1 = record([0.5] * 4, smape_lit=0.3, lit_pixels=7)
        r2 = record([0.4] * 4, seed=2)
        rows = agg.config_rows([(run(seed=1), r1), (run(seed=2), r2)])
        self.assertIsNone(rows[0]["smape_lit"])
        self.assertAlmostEqual(rows[0]["smape"], 0.45)
        r2 = record([0.4] * 4, seed=2, smape_lit=0.1, lit_pixels=7)
        self.assertAlmostEqual(agg.config_rows([(run(seed=1), r1), (run(seed=2), r2)])[0]["smape_lit"], 0.2)

    def test_picture_runs(self):
        # Chart 4's runs: contact, detail and glossy at 1 and 2 rpp with the defaults, seed 1 only.
        import sweep
        for scene in ("contact", "detail", "glossy"):
            self.assertTrue(sweep.is_picture(run(scene=scene)), scene)
            self.assertTrue(sweep.is_picture(run(scene=scene, rpp=2.0)), scene)
            self.assertFalse(sweep.is_picture(run(scene=scene, seed=2)), scene)
        self.assertFalse(sweep.is_picture(run(scene="animated")))
        self.assertFalse(sweep.is_picture(run(variant="r2")))
        self.assertTrue(any(r["scene"] == "detail" and sweep.is_picture(r) for r in plan.plan("study")))

    def test_configurations_stay_apart(self):
        pairs = [(run(seed=1), record([0.4] * 4)), (run(seed=1, rpp=2.0), record([0.2] * 4))]
        self.assertEqual(len(agg.config_rows(pairs)), 2)

    def test_series_and_age(self):
        pairs = [(run(seed=1), record([0.4, 0.2], warmup=0)), (run(seed=2), record([0.2, 0.2], warmup=0))]
        s = list(agg.series(pairs).values())[0]
        self.assertAlmostEqual(s["frames"]["smape"][0], 0.3)
        self.assertIsNone(s["frames"]["flicker"][0])
        self.assertAlmostEqual(s["age"][0]["smape"], 0.5)
        self.assertEqual(s["age"][1]["pixels"], 60)

    def test_csv_round_trip(self):
        rows = agg.config_rows([(run(method="none"), record([0.4] * 4))])
        with tempfile.TemporaryDirectory() as d:
            p = os.path.join(d, "x.csv")
            agg.write_csv(p, rows, agg.COLUMNS)
            back = agg.read_csv(p)
        self.assertEqual(back[0]["method"], "none")
        self.assertEqual(back[0]["width"], 8)
        self.assertIsNone(back[0]["smape_glossy"])
        self.assertAlmostEqual(back[0]["smape"], 0.4)


class TargetsTest(unittest.TestCase):
    @staticmethod
    def row(method, rpp, smape, ms=10.0, bias_contact=-0.2, smape_contact=0.5, **kw):
        r = dict(scene="contact", method=method, variant="default", visibility="reuse", rpp=rpp,
                 normalization="inv_m", bias_correction="off", smape=smape, ms_frame=ms, ms_spatial=ms / 2,
                 bias_contact=bias_contact, smape_contact=smape_contact)
        r.update(kw)
        return r

    def test_contact_targets(self):
        R = self.row
        rows = [R("geometric", 1.0, 0.4, smape_contact=0.8), R("geometric", 2.0, 0.3, bias_contact=-0.4),
                R("pdfsim", 1.0, 0.3, ms=10.5, smape_contact=0.4),
                R("pdfsim", 1.0, 0.2, smape_contact=0.3, normalization="pairwise"),
                R("pdfsim", 2.0, 0.25, bias_contact=-0.08),
                R("hybrid", 1.0, 0.35), R("hybrid", 1.25, 0.3), R("hybrid", 2.0, 0.2, bias_contact=-0.2)]
        q = targets.contact_quality(rows)
        self.assertAlmostEqual(q["pdfsim_image"][0], 0.5)  # the pairwise row is the best mode
        self.assertIn("pairwise", q["pdfsim_image"][1])
        self.assertAlmostEqual(q["pdfsim_contact"][0], 0.375)
        self.assertAlmostEqual(q["hybrid_image"][0], 0.875)
        b = targets.contact_bias(rows)
        self.assertAlmostEqual(b["pdfsim"][0], 0.2)
        self.assertAlmostEqual(b["hybrid"][0], 0.5)
        reach, g2, _ = targets.hybrid_break_even(rows)
        self.assertEqual(reach, 1.25)
        ft = [r for r in targets.frame_time(rows) if r["method"] == "pdfsim" and r["rpp"] == 1.0]
        self.assertAlmostEqual(ft[0]["frame"], 1.05)
        md = targets.markdown(rows, [])
        self.assertIn("missed by 0.04", md)  # 1.05 against 1.01
        self.assertIn("| met |", md)

    def test_radius_variants_compare_at_their_own_radius(self):
        # At r = 4 pdfsim's 0.1 would be 0.25 x geometric's default-radius 0.4, a false "met": the
        # best-mode targets leave the radius variants out, the radius table compares with
        # geometric at r = 4 (0.1 / 0.2 = 0.5).
        R = self.row
        rows = [R("geometric", 1.0, 0.4, smape_contact=0.8), R("pdfsim", 1.0, 0.3, smape_contact=0.4),
                R("hybrid", 1.0, 0.35, smape_contact=0.6),
                R("geometric", 1.0, 0.2, smape_contact=0.4, variant="r4"), R("pdfsim", 1.0, 0.1, smape_contact=0.3, variant="r4"),
                R("hybrid", 1.0, 0.15, smape_contact=0.2, variant="r4"),
                R("geometric", 2.0, 0.3, bias_contact=-0.4), R("pdfsim", 2.0, 0.25, bias_contact=-0.2),
                R("geometric", 2.0, 0.1, bias_contact=-0.1, variant="r4"), R("pdfsim", 2.0, 0.1, bias_contact=0.0, variant="r4")]
        q = targets.contact_quality(rows)
        self.assertAlmostEqual(q["pdfsim_image"][0], 0.75)
        self.assertAlmostEqual(q["pdfsim_contact"][0], 0.5)
        self.assertAlmostEqual(q["hybrid_image_best"][0], 0.875)
        self.assertAlmostEqual(targets.contact_bias(rows)["pdfsim_best"][0], 0.5)
        rt = targets.radius_table(rows)
        self.assertEqual([r["radius"] for r in rt], [4, 30])
        self.assertAlmostEqual(rt[0]["pdfsim_ratio"], 0.5)
        self.assertAlmostEqual(rt[0]["hybrid_contact_ratio"], 0.5)
        self.assertAlmostEqual(rt[0]["geometric_bias2"], -0.1)
        self.assertIsNone(rt[0]["hybrid_bias2"])
        self.assertAlmostEqual(rt[1]["pdfsim_ratio"], 0.75)
        md = targets.markdown(rows, [])
        self.assertIn("| 4 | 0.2000 | 0.500 | 0.750 | 0.750 | 0.500 | -0.1000, +0.0000, - |", md)
        # Without radius variants there is no radius section.
        self.assertEqual(targets.radius_table([r for r in rows if r["variant"] == "default"]), [])
        for v, radius in targets.RADIUS_VARIANTS.items():  # the plan's knobs say the same radius
            self.assertEqual(plan.VARIANTS[v][0], ["--radius", str(radius)])

    def test_detail_targets_at_each_radius(self):
        # The detail scene gets the quality targets at the default radius and at each radius variant,
        # each against geometric at that radius; its best mode at r = 2 is found among the r = 2 modes
        # only (the pairwise row at 2 px, not the default radius's rows), and contact's table is not
        # changed by the detail rows.
        R = lambda *a, **kw: self.row(*a, scene="detail", **kw)  # noqa: E731
        rows = [R("geometric", 1.0, 0.4, smape_contact=0.8), R("pdfsim", 1.0, 0.2, smape_contact=0.6),
                R("hybrid", 1.0, 0.3, smape_contact=0.6),
                R("geometric", 1.0, 0.1, smape_contact=0.2, variant="r2"), R("pdfsim", 1.0, 0.09, smape_contact=0.15, variant="r2"),
                R("pdfsim", 1.0, 0.06, smape_contact=0.18, variant="r2", normalization="pairwise"),
                R("hybrid", 1.0, 0.08, smape_contact=0.1, variant="r2"),
                self.row("geometric", 1.0, 0.5, smape_contact=0.8), self.row("pdfsim", 1.0, 0.45, smape_contact=0.7)]
        q = targets.scene_quality(rows, "detail", "r2")
        self.assertAlmostEqual(q["pdfsim_image"][0], 0.6)
        self.assertIn("r2, pairwise", q["pdfsim_image"][1])
        self.assertAlmostEqual(q["pdfsim_contact"][0], 0.75)
        self.assertAlmostEqual(q["hybrid_image"][0], 0.8)
        q = targets.scene_quality(rows, "detail")
        self.assertAlmostEqual(q["pdfsim_image"][0], 0.5)
        self.assertNotIn("pdfsim_lit", q)  # no smape_lit in these rows
        for r in rows:
            r["smape_lit"] = {"geometric": 0.25, "pdfsim": 0.2, "hybrid": 0.15}[r["method"]]
        q = targets.scene_quality(rows, "detail")
        self.assertAlmostEqual(q["pdfsim_lit"][0], 0.8)
        self.assertAlmostEqual(q["hybrid_lit"][0], 0.6)
        self.assertIn("| reading: hybrid (defaults), SMAPE over the pixels the reference lights (R > 0) | - | 0.600 x |",
                      targets.markdown(rows, []))
        self.assertAlmostEqual(targets.contact_quality(rows)["pdfsim_image"][0], 0.9)
        md = targets.markdown(rows, [])
        self.assertIn("## Detail scene, 1 rpp with visibility reuse, radius 2 px", md)
        self.assertIn("## Detail scene, 1 rpp with visibility reuse, radius 30 px", md)
        self.assertIn("| best pdfsim mode, SMAPE over the image | <= 0.55 x geometric | 0.600 x | r2, pairwise, off | 0.0600 / 0.1000 |", md)
        self.assertIn("## The spatial radius (detail,", md)
        self.assertNotIn("## The spatial radius (contact,", md)

    def test_darkening_by_rise_at_the_talks_share(self):
        # Each rise ratio's lobe methods against geometric at the same ratio and radius, never against
        # another ratio's geometric; the rise variants stay out of the default radius's best modes.
        R = self.row
        rows = [R("geometric", 2.0, 0.3, bias_contact=-0.4), R("pdfsim", 2.0, 0.25, bias_contact=0.3),
                R("geometric", 2.0, 0.2, bias_contact=-0.2, variant="r2"), R("pdfsim", 2.0, 0.1, bias_contact=0.1, variant="r2"),
                R("hybrid", 2.0, 0.1, bias_contact=0.08, variant="r2"),
                R("geometric", 2.0, 0.2, bias_contact=-0.4, variant="r2-rise0"),
                R("pdfsim", 2.0, 0.1, bias_contact=-0.04, variant="r2-rise0"),
                R("hybrid", 2.0, 0.1, bias_contact=0.2, variant="r2-rise0")]
        d = targets.darkening_by_rise(rows, "contact")
        self.assertEqual([e["rise"] for e in d], [0, 2])
        self.assertAlmostEqual(d[0]["pdfsim"][1], 0.1)
        self.assertAlmostEqual(d[0]["hybrid"][1], 0.5)
        self.assertAlmostEqual(d[1]["pdfsim"][1], 0.5)
        self.assertAlmostEqual(d[1]["hybrid"][1], 0.4)
        self.assertAlmostEqual(targets.contact_bias(rows)["pdfsim_best"][0], 0.75)  # the default radius only
        md = targets.markdown(rows, [])
        self.assertIn("| 0 (`r2-rise0`) | -0.4000 | -0.0400 | 0.100 | met |", md)
        self.assertEqual(targets.darkening_by_rise(rows, "detail"), [])
        for v, ratio in targets.RISE_VARIANTS_R2:  # the plan's knobs say the same ratio
            if v != "r2":
                self.assertEqual(plan.VARIANTS[v][0], ["--radius", "2", "--history-rise-ratio", str(ratio)])

    def test_frame_time_from_the_timing_part(self):
        rows = [self.row("geometric", 1.0, 0.4, ms=10.0), self.row("hybrid", 1.0, 0.3, ms=30.0)]
        trows = [dict(scene="contact", method="geometric", rpp=1.0, ms_frame=8.0, ms_spatial=4.0, seeds=4),
                 dict(scene="contact", method="hybrid", rpp=1.0, ms_frame=8.4, ms_spatial=4.4, seeds=4)]
        ft = targets.frame_time(rows, trows)
        self.assertEqual(len(ft), 1)
        self.assertAlmostEqual(ft[0]["frame"], 1.05)  # not 3.0 from the main rows
        self.assertEqual(ft[0]["source"], "timing part")
        self.assertAlmostEqual(targets.frame_time(rows)[0]["frame"], 3.0)

    def test_paired_spatial_pooled_over_repeats(self):
        # Repeat 1: ratios 2 and 2; repeat 2: ratios 1.5 and 6 (geometric mean 3). Pooled geometric
        # mean = (2 * 2 * 1.5 * 6) ** (1 / 4) = 6 ** 0.5, not the mean of the ratios (2.875) nor the
        # ratio of the means; frame ratio = F / (F - d) with d the mean difference (1+2+1+5)/4 = 2.25.
        recs = [dict(record([0.5] * 4, frame_ms=(20.0, 20.0)), paired_spatial=dict(ms=[2.0, 4.0], baseline_ms=[1.0, 2.0])),
                dict(record([0.5] * 4, seed=2, frame_ms=(20.0, 20.0)),
                     paired_spatial=dict(ms=[3.0, 6.0], baseline_ms=[2.0, 1.0]))]
        runs = [run(part="timing", trace=0, paired=4, seed=1), run(part="timing", trace=0, paired=4, seed=2)]
        row = agg.scaling_rows(list(zip(runs, recs)))[0]
        self.assertEqual(row["paired_pairs"], 4)
        self.assertAlmostEqual(row["spatial_ratio_paired"], 6 ** 0.5)
        self.assertLess(row["spatial_ratio_paired_lo"], 6 ** 0.5)
        self.assertGreater(row["spatial_ratio_paired_hi"], 6 ** 0.5)
        self.assertAlmostEqual(row["spatial_ratio_paired_repeat_sd"], 1.0 / 2 ** 0.5)  # sd of 2 and 3
        self.assertAlmostEqual(row["frame_ratio_paired"], 20.0 / (20.0 - 2.25))
        # Without the record field (main part, old records) the columns stay empty.
        row = agg.scaling_rows([(run(part="timing", trace=0), record([0.5] * 4))])[0]
        self.assertIsNone(row["spatial_ratio_paired"])
        self.assertIsNone(row["frame_ratio_paired"])

    def test_paired_on_timing_runs_and_image_sizes(self):
        # The timing part, and the scaling part's image sizes at the scene's light count (not the
        # other light counts: the heuristics do not differ in the pass that grows with the lights).
        for mode in ("tiny", "quick", "study", "full"):
            s = plan.MODES[mode]["scaling"]
            sized = 0
            for r in plan.plan(mode):
                a = plan.sample_args(r, "/c")
                want = r["part"] == "timing" or (r["part"] == "scaling" and (r["width"], r["height"]) in s["sizes"]
                                                 and r["vpls"] == s["vpls"] and r["variant"] == "default")
                self.assertEqual("--paired-spatial-timing" in a, want, (mode, r))
                sized += r["part"] == "scaling" and want
            self.assertEqual(sized, len(s["sizes"]) * len(s["methods"]) * s.get("repeats", 1), mode)
        # Stated independently for the study: exactly its three image sizes at the scene's own light
        # count carry the pairs, never a light-count point.
        paired = {(r["width"], r["height"], r["vpls"]) for r in plan.plan("study")
                  if r["part"] == "scaling" and r.get("paired")}
        self.assertEqual(paired, {(80, 45, None), (160, 90, None), (320, 180, None)})

    def test_scaling_paired_by_size(self):
        # Per size the paired ratio and its interval, and the largest over the smallest ratio.
        srows = [dict(method="hybrid", pixels=p, neighbors=4, vpls=10, ms_spatial=1.0, ms_frame=5.0, ms_initial=1.0,
                      spatial_ratio_paired=v, spatial_ratio_paired_lo=v - 0.01, spatial_ratio_paired_hi=v + 0.01)
                 for p, v in ((400, 0.95), (100, 1.02), (1600, 1.00))]
        s = targets.scaling(srows)[0]
        self.assertEqual([p for p, _, _, _ in s["paired"]], [100, 400, 1600])
        text = targets.markdown([], srows, [], [])
        self.assertIn("over 100 px, 400 px, 1600 px: 1.020 [1.010, 1.030], 0.950 [0.940, 0.960], 1.000 [0.990, 1.010]; "
                      "largest / smallest 1.074", text)
        # Rows without pairs (older sweeps) give no paired line.
        for r in srows:
            r["spatial_ratio_paired"] = None
        self.assertNotIn("(paired) over", targets.markdown([], srows, [], []))

    def test_light_tiles_series(self):
        # The study's light-count series runs again with light tiles for the hybrid only, each
        # point right after its run without them, with --light-tiles 128 and no timing extras.
        spec = plan.MODES["study"]["scaling"]
        runs = [r for r in plan.plan("study") if r["part"] == "scaling"]
        tiles = [r for r in runs if r["variant"] == "tiles"]
        self.assertEqual(len(tiles), 6 * 3)  # 1000, 10k, 100k, 300k, the scene's 1M, 4M; 3 repeats
        self.assertEqual({r["method"] for r in tiles}, {"hybrid"})
        self.assertEqual({(r["width"], r["height"]) for r in tiles}, {spec["base"]})
        for r in tiles:
            i = runs.index(r)
            self.assertEqual(dict(runs[i - 1], variant="tiles"), dict(r, **{k: runs[i - 1][k] for k in ("paired", "neighbor_scaling") if k in runs[i - 1]}))
            a = plan.sample_args(r, "/c")
            self.assertEqual(a[a.index("--light-tiles") + 1], "128")
            self.assertNotIn("--paired-spatial-timing", a)
            self.assertNotIn("--neighbor-scaling-timing", a)
        self.assertFalse(any("--light-tiles" in plan.sample_args(r, "/c") for r in runs if r["variant"] != "tiles"))
        # The targets keep the two series apart and add initial + presampling.
        srows = [dict(method="hybrid", variant=v, pixels=100, neighbors=4, vpls=n, ms_spatial=1.0, ms_frame=f,
                      ms_initial=i, ms_presample=p)
                 for v, n, f, i, p in (("default", 1000, 10.0, 2.0, None), ("default", 10 ** 6, 14.0, 6.0, None),
                                       ("tiles", 1000, 11.0, 2.5, 0.5), ("tiles", 10 ** 6, 12.0, 2.5, 1.5))]
        s = targets.scaling(srows)[0]
        self.assertEqual([v for v, _, _ in s["vpls"]], [1000, 10 ** 6])
        self.assertEqual(s["tiles"], [(1000, 11.0, 2.5, 0.5), (10 ** 6, 12.0, 2.5, 1.5)])
        text = targets.markdown([], srows, [], [])
        self.assertIn("1000 -> 1000000 lights: x1.400", text)
        self.assertIn("(initial pass: 2.50, 2.50; presampling: 0.50, 1.50; the two: 3.00, 4.00); "
                      "1000 -> 1000000 lights: frame x1.091, initial + presampling x1.333", text)
        # Without ms_*_min the medians are the same values: initial 2 -> 6 (x3), tiles 3 -> 4.
        self.assertIn("medians over all frames: initial pass without tiles 2.00, 6.00; with tiles 2.50, 2.50, "
                      "presampling 0.50, 1.50, the two 3.00, 4.00; 1000 -> 1000000 lights: x3.000 without, x1.333 with", text)

    def test_frame_time_verdict_reads_the_paired_ratio(self):
        rows = [self.row("geometric", 1.0, 0.4, ms=10.0), self.row("hybrid", 1.0, 0.3, ms=30.0)]
        trows = [dict(scene="contact", method="geometric", rpp=1.0, ms_frame=8.0, ms_spatial=4.0, seeds=4,
                      spatial_ratio_paired=1.001, spatial_ratio_paired_lo=0.99, spatial_ratio_paired_hi=1.012),
                 dict(scene="contact", method="hybrid", rpp=1.0, ms_frame=8.0, ms_spatial=4.0, seeds=4,
                      frame_ratio_paired=1.03, spatial_ratio_paired=1.06, spatial_ratio_paired_lo=1.05,
                      spatial_ratio_paired_hi=1.07)]
        ft = targets.frame_time(rows, trows)
        self.assertAlmostEqual(ft[0]["frame"], 1.0)
        self.assertAlmostEqual(ft[0]["paired_frame"], 1.03)
        md = targets.markdown(rows, [], trows)
        self.assertIn("1.060 [1.050, 1.070]", md)
        self.assertIn("missed by 0.02", md)  # the paired 1.03, not the median ratio 1.00
        self.assertIn("Null check", md)
        self.assertIn("1.001 [0.990, 1.012]", md)

    def test_neighbor_scaling_one_run_per_method(self):
        # The k series is timed inside the base-size scaling run of each method (no run per k), and
        # only there the sample gets --neighbor-scaling-timing.
        for mode in ("tiny", "quick", "study", "full"):
            spec = plan.MODES[mode]["scaling"]
            runs = [r for r in plan.plan(mode) if r["part"] == "scaling"]
            inter = [r for r in runs if r.get("neighbor_scaling")]
            self.assertEqual(sorted(r["method"] for r in inter), sorted(spec["methods"]), mode)
            self.assertEqual({r["neighbors"] for r in runs}, {4}, mode)
            for r in inter:
                self.assertEqual((r["width"], r["height"]), spec["base"], mode)
            for r in plan.plan(mode):
                a = plan.sample_args(r, "/c")
                self.assertEqual("--neighbor-scaling-timing" in a, bool(r.get("neighbor_scaling")), mode)

    def test_scaling_repeats_interleaved(self):
        # study: every size and light-count point 3 times (seed = repeat), the repeat outermost.
        spec = plan.MODES["study"]["scaling"]
        runs = [r for r in plan.plan("study") if r["part"] == "scaling"]
        seeds = [r["seed"] for r in runs]
        self.assertEqual(seeds, sorted(seeds))  # all of repeat 1, then all of repeat 2, ...
        points = {}
        for r in runs:
            points.setdefault((r["method"], r["width"], r["height"], r["vpls"]), set()).add(r["seed"])
        self.assertEqual({frozenset(v) for v in points.values()}, {frozenset(range(1, spec["repeats"] + 1))})
        self.assertEqual({r["seed"] for r in runs if r.get("neighbor_scaling")}, {1})
        # The scene's own light count (None) is the base point: no second run of it under its
        # number (contact: 1M VPLs), which the rows would pool into twice the runs of any other point.
        base = [r for r in runs if (r["width"], r["height"]) == spec["base"] and r["method"] == "hybrid" and r["seed"] == 1
                and r["variant"] == "default"]
        self.assertEqual(sorted(str(r["vpls"]) for r in base), ["1000", "10000", "100000", "300000", "4000000", "None"])

    def test_scaling_rows_pool_the_neighbour_timed_run(self):
        # Repeat 1 of the base point times the neighbours after its frames, repeats 2 and 3 do not:
        # the frames are the same point's, so one row with 3 seeds (and frames pooled: the minimum
        # over all of them).
        runs = [run(part="scaling", trace=0, seed=1, neighbor_scaling=18), run(part="scaling", trace=0, seed=2),
                run(part="scaling", trace=0, seed=3)]
        recs = [record([0.5] * 4, frame_ms=(9.0, 12.0)), record([0.5] * 4, seed=2, frame_ms=(11.0, 12.0)),
                record([0.5] * 4, seed=3, frame_ms=(7.0, 12.0))]
        rows = agg.scaling_rows(list(zip(runs, recs)))
        self.assertEqual(len(rows), 1)
        self.assertEqual(rows[0]["seeds"], 3)
        self.assertEqual(rows[0]["ms_frame_min"], 7.0)

    def test_neighbor_rows_and_target(self):
        ns = dict(rounds=5, neighbors=[1, 2, 3], ms_profile=[10.0, 10.5, 11.0], ms_median=[10.1, 10.4, 11.2],
                  intercept_ms=9.5, per_neighbor_ms=0.5, r2=0.97, max_residual_ms=0.01, max_residual_fraction=0.01,
                  per_neighbor_fraction=0.5 / 9.5, per_neighbor_fraction_ci95=[0.04, 0.06])
        recs = [dict(record([0.5] * 4), neighbor_scaling=ns), record([0.5] * 4)]
        runs = [run(part="scaling", trace=0, neighbor_scaling=5), run(part="scaling", trace=0, width=16)]
        rows = agg.neighbor_rows(list(zip(runs, recs)))
        self.assertEqual([r["neighbors"] for r in rows], [1, 2, 3])  # the record without the field adds none
        self.assertEqual([r["ms_spatial_profile"] for r in rows], [10.0, 10.5, 11.0])
        self.assertEqual(rows[2]["ms_spatial_median"], 11.2)
        self.assertEqual((rows[0]["per_neighbor_fraction_lo"], rows[0]["per_neighbor_fraction_hi"]), (0.04, 0.06))
        self.assertEqual(rows[0]["pixels"], 64)
        # Through the CSV and into the targets: the run's own numbers and the R^2 verdict.
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "n.csv")
            agg.write_csv(path, rows, agg.NEIGHBOR_COLUMNS)
            back = agg.read_csv(path)
        md = targets.markdown([], [], [], back)
        self.assertIn("9.50 + 0.500 k ms, R^2 0.970", md)
        self.assertIn("5.3 % of the pass without neighbours [4.0 %, 6.0 %]; linear", md)
        curved = [dict(r, r2=0.9) for r in back]
        self.assertIn("not linear by that reading", targets.markdown([], [], [], curved))

    def test_verdict(self):
        self.assertEqual(targets._verdict(0.5, 0.55), "met")
        self.assertTrue(targets._verdict(0.66, 0.55).startswith("missed by 0.11"))
        self.assertEqual(targets._verdict(None, 1.0), "not in this sweep")

    def test_scaling_fit(self):
        srows = [dict(method="hybrid", pixels=100, neighbors=k, vpls=10, ms_spatial=1.0 + 0.5 * k, ms_frame=5.0 + k,
                      ms_initial=1.0) for k in (1, 2, 4, 8)]
        s = targets.scaling(srows)[0]
        self.assertAlmostEqual(s["fit"][1], 0.5)
        self.assertAlmostEqual(s["fit"][2], 1.0)
        self.assertTrue(math.isclose(s["per_px"][0][1], 3.0 / 100 * 1e6))


if __name__ == "__main__":
    unittest.main()
