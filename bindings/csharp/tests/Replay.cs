// Replay.cs — the C# binding's test program: plays bindings/tests/sequence.txt through
// Mien.cs and prints what bindings/tests/replay.c prints through the C API (ctest
// requires the two texts equal, bit for bit); opens files as banks and prints the
// refusals as replay.c --open does; writes the hostile blobs the JS tests use.
//
//   mono MienReplay.exe BANK SCRIPT | --open FILE... | --hostile BANK DIR | --api BANK |
//                       --bench BANK N
using System;
using System.Collections.Generic;
using System.Diagnostics;
using System.Globalization;
using System.IO;
using System.Text;
using Mien;

static class Replay
{
    static string Bits(string label, float[] v, int n)
    {
        var sb = new StringBuilder(label);
        for (int i = 0; i < n; ++i) sb.Append(' ').Append(BitConverter.ToUInt32(BitConverter.GetBytes(v[i]), 0).ToString("x8"));
        return sb.ToString();
    }

    static float F(string s) => float.Parse(s, CultureInfo.InvariantCulture);

    static int Play(string bankPath, string scriptPath)
    {
        using (var bank = Bank.Open(File.ReadAllBytes(bankPath)))
        {
            var settings = new ExpresserSettings();
            Expresser face = null;
            RigMap rig = null;
            var weights = new float[bank.ControlCount];
            float[] targets = null;
            var o = Console.Out;
            foreach (var raw in File.ReadAllLines(scriptPath))
            {
                var w = raw.Trim().Split(new[] { ' ', '\t' }, StringSplitOptions.RemoveEmptyEntries);
                if (w.Length == 0 || w[0].StartsWith("#")) continue;
                ExpressResult r;
                switch (w[0])
                {
                    case "seed": settings.Seed = ulong.Parse(w[1]); break;
                    case "liveliness": settings.LivelinessEnabled = w[1] != "0"; break;
                    case "create": face = bank.CreateExpresser(settings); break;
                    case "express":
                        r = face.Express((Emotion)int.Parse(w[1]), F(w[2]));
                        o.Write($"express {(int)r.Status} {(int)r.Emotion} {r.Variant}\n");
                        break;
                    case "blend":
                        r = face.Blend((Emotion)int.Parse(w[1]), F(w[2]), F(w[3]));
                        o.Write($"express {(int)r.Status} {(int)r.Emotion} {r.Variant}\n");
                        break;
                    case "look": face.LookAt(F(w[1]), F(w[2])); break;
                    case "ahead": face.LookAhead(); break;
                    case "speaking": face.SetSpeaking(w[1] != "0"); break;
                    case "gain": face.SetRegionGain((Region)int.Parse(w[1]), F(w[2]), F(w[3])); break;
                    case "update":
                        float dt = F(w[1]);
                        // The last update with the weights in the same call (mien_update_weights).
                        int updates = int.Parse(w[2]);
                        for (int i = updates; i > 1; --i) face.Update(dt);
                        if (updates > 0) face.Update(dt, weights);
                        else face.CopyWeights(weights);
                        o.Write(Bits("weights", weights, weights.Length) + "\n");
                        break;
                    case "rig":
                        rig?.Dispose();
                        var names = new string[w.Length - 1];
                        Array.Copy(w, 1, names, 0, names.Length);
                        rig = bank.CreateRigMap(names);
                        targets = new float[names.Length];
                        break;
                    case "apply":
                        rig.Apply(face, targets);
                        o.Write(Bits("targets", targets, targets.Length) + "\n");
                        break;
                    default: throw new Exception("replay: cannot read the script line: " + raw);
                }
            }
        }
        return 0;
    }

    static int Open(string[] files)
    {
        foreach (var f in files)
        {
            var name = Path.GetFileName(f);
            try
            {
                Bank.Open(File.ReadAllBytes(f)).Dispose();
                Console.Out.Write($"{name}: ok\n");
            }
            catch (MienException e)
            {
                Console.Out.Write($"{name}: refused: {StatusName(e.Status)}: {e.Message}\n");
            }
        }
        return 0;
    }

    // mien_status_name's words, spelled as the C API spells them.
    static string StatusName(Status s)
    {
        switch (s)
        {
            case Status.ChecksumMismatch: return "checksum mismatch";
            case Status.UnsupportedVersion: return "unsupported version";
            case Status.CapacityExceeded: return "capacity exceeded";
            case Status.InvalidArgument: return "invalid argument";
            case Status.OutOfMemory: return "out of memory";
            default: return s.ToString().ToLowerInvariant();
        }
    }

    // The same hostile blobs as bindings/js/test/hostile.test.mjs.
    static int Hostile(string bankPath, string dir)
    {
        var g = File.ReadAllBytes(bankPath);
        Func<int, byte[]> flip = at => { var b = (byte[])g.Clone(); b[at] ^= 0x10; return b; };
        var grown = (byte[])g.Clone();
        BitConverter.GetBytes(0x7fffffff).CopyTo(grown, 0);
        var lying = new byte[g.Length + 64];
        g.CopyTo(lying, 0);
        var foreign = (byte[])g.Clone();
        Encoding.ASCII.GetBytes("NOPE").CopyTo(foreign, 4);
        var truncated = new byte[g.Length >> 1];
        Array.Copy(g, truncated, truncated.Length);
        var four = new byte[4];
        Array.Copy(g, four, 4);
        var blobs = new List<KeyValuePair<string, byte[]>> {
            new KeyValuePair<string, byte[]>("empty.bin", new byte[0]),
            new KeyValuePair<string, byte[]>("four-bytes.bin", four),
            new KeyValuePair<string, byte[]>("truncated.bin", truncated),
            new KeyValuePair<string, byte[]>("foreign.bin", foreign),
            new KeyValuePair<string, byte[]>("flipped-middle.bin", flip(g.Length >> 1)),
            new KeyValuePair<string, byte[]>("flipped-late.bin", flip(g.Length - 9)),
            new KeyValuePair<string, byte[]>("root-offset.bin", grown),
            new KeyValuePair<string, byte[]>("trailing-bytes.bin", lying),
            new KeyValuePair<string, byte[]>("png.bin", new byte[] { 0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0, 0, 0, 13 }),
            new KeyValuePair<string, byte[]>("good.bin", g),
        };
        Directory.CreateDirectory(dir);
        foreach (var kv in blobs) File.WriteAllBytes(Path.Combine(dir, kv.Key), kv.Value);
        return 0;
    }

    static void Expect(bool ok, string what)
    {
        if (!ok) throw new Exception("api: " + what);
    }

    // What a Unity developer relies on beyond bit-equality: exceptions with the runtime's
    // messages, lifetimes kept by the handles, crowds equal to single agents.
    static int Api(string bankPath)
    {
        var bytes = File.ReadAllBytes(bankPath);
        var bank = Bank.Open(bytes);
        Expect(bank.ControlCount > 0 && bank.FindControl("AU12") >= 0, "controls");
        Expect(bank.VariantCount(Emotion.Anger) > 0, "anger variants");
        Expect(bank.Timing.Fps > 0 && bank.Timing.FramesPerKey >= 1, "timing");
        try { bank.CreateExpresser(new ExpresserSettings { MaxGain = 0.5f }); Expect(false, "max_gain 0.5 refused"); }
        catch (MienException e) { Expect(e.Status == Status.InvalidArgument && e.Message.Contains("max_gain") && !e.Message.Contains("\n"), "max_gain message: " + e.Message); }
        try { bank.CreateRigMap(new[] { "jawOpen" }, rows: new[] { new MappingRow("AU999", "jawOpen", 1) }); Expect(false, "AU999 refused"); }
        catch (MienException e) { Expect(e.Status == Status.Invalid && e.Message.Contains("AU999"), "rig row message: " + e.Message); }
        var face = bank.CreateExpresser(new ExpresserSettings { Seed = 3, LivelinessEnabled = true });
        var r = face.Express(Emotion.Anger, 7f);
        Expect(r.Status == ExpressStatus.IntensityClamped && r.Emotion == Emotion.Anger && r.Variant >= 0, "express clamps");
        Expect(face.Blend(Emotion.Happiness, 0.5f, 0.2f).Status == ExpressStatus.Ok, "blend");
        face.LookAt(25, -5);
        for (int i = 0; i < 120; ++i) face.Update(1f / 60f);
        Expect(face.BlendAmount(Emotion.Happiness) == 0.5f, "blend amount");
        var live = face.Liveliness;
        Expect(live.EyeYaw > 10 && live.EyeYaw <= 26, "eyes towards 25 degrees: " + live.EyeYaw);
        Expect(face.Phase == Phase.Hold, "phase");
        try { face.CopyWeights(new float[1]); Expect(false, "a short buffer refused"); }
        catch (MienException e) { Expect(e.Status == Status.InvalidArgument, "short buffer"); }
        // Update(dt, weights) is Update(dt) + CopyWeights(weights), to the bit; a short buffer
        // is refused before time advances.
        {
            var twin = bank.CreateExpresser(new ExpresserSettings { Seed = 3, LivelinessEnabled = true });
            var solo = bank.CreateExpresser(new ExpresserSettings { Seed = 3, LivelinessEnabled = true });
            twin.Express(Emotion.Fear, 0.9f);
            solo.Express(Emotion.Fear, 0.9f);
            var fused = new float[bank.ControlCount];
            var apart = new float[bank.ControlCount];
            bool same = true, moved = false;
            for (int i = 0; i < 90; ++i)
            {
                twin.Update(1f / 60f, fused);
                solo.Update(1f / 60f);
                solo.CopyWeights(apart);
                same &= Convert.ToBase64String(Bytes(fused)) == Convert.ToBase64String(Bytes(apart));
                moved |= Array.Exists(fused, x => x > 0);
            }
            Expect(same && moved, "Update(dt, weights) gives Update + CopyWeights's bits");
            try { twin.Update(1f / 60f, new float[1]); Expect(false, "a short fused buffer refused"); }
            catch (MienException e) { Expect(e.Status == Status.InvalidArgument, "short fused buffer"); }
            twin.Update(0f, fused);
            Expect(Convert.ToBase64String(Bytes(fused)) == Convert.ToBase64String(Bytes(apart)), "the refused call did not advance time");
            twin.Dispose();
            solo.Dispose();
        }
        // A Span over the middle of a larger buffer (mcs 6.8 miscompiles stackalloc to Span).
        var backing = new float[bank.ControlCount + 3];
        var span = new Span<float>(backing, 2, bank.ControlCount);
        face.CopyWeights(span);
        Expect(backing[0] == 0 && backing[1] == 0 && backing[bank.ControlCount + 2] == 0, "only the span written");
        Expect(Convert.ToBase64String(Bytes(span.ToArray())) == Convert.ToBase64String(Bytes(face.Weights)) &&
               Array.Exists(face.Weights, x => x > 0), "weights into a Span");
        // Three.js-like use from Unity: a rig map over blend-shape names.
        var rig = bank.CreateRigMap(new[] { "jawOpen", "mouthSmileLeft", "mouthSmileRight", "tongueOut" });
        Expect(rig.UndrivenTargets.Length == 1 && rig.UndrivenTargets[0] == "tongueOut", "undriven tongueOut");
        var t = new float[4];
        var happy = bank.CreateExpresser(new ExpresserSettings { Seed = 2 });
        happy.Express(Emotion.Happiness, 1f);
        for (int i = 0; i < 60; ++i) happy.Update(1f / 60f);
        rig.Apply(happy, t);
        Expect(t[1] > 0.2f && t[1] == t[2] && t[3] == 0, "a symmetric smile");
        // Crowd agents equal single agents of their seeds.
        var crowd = bank.CreateCrowd(5, new ExpresserSettings { Seed = 40, AfterPlay = AfterPlay.Loop });
        var singles = new Expresser[5];
        var emotions = new[] { Emotion.Anger, Emotion.Fear, Emotion.Happiness, Emotion.Sadness, Emotion.Surprise };
        for (int i = 0; i < 5; ++i)
        {
            singles[i] = bank.CreateExpresser(new ExpresserSettings { Seed = 40 + (ulong)i, AfterPlay = AfterPlay.Loop });
            crowd[i].Express(emotions[i], 0.8f);
            singles[i].Express(emotions[i], 0.8f);
        }
        for (int f = 0; f < 90; ++f)
        {
            crowd.Update(1f / 60f);
            foreach (var s in singles) s.Update(1f / 60f);
        }
        var all = new float[5 * bank.ControlCount];
        Expect(crowd.CopyWeights(all) == 5, "five agents copied");
        var tail = new float[2 * bank.ControlCount];
        Expect(crowd.CopyWeights(tail, 3, 10) == 2, "the range clamped to the crowd");
        for (int i = 0; i < 5; ++i)
        {
            var one = singles[i].Weights;
            Expect(Convert.ToBase64String(Bytes(crowd[i].Weights)) == Convert.ToBase64String(Bytes(one)), "crowd agent " + i);
            var slice = new float[bank.ControlCount];
            Array.Copy(all, i * bank.ControlCount, slice, 0, slice.Length);
            Expect(Convert.ToBase64String(Bytes(slice)) == Convert.ToBase64String(Bytes(one)), "crowd weights of agent " + i);
            if (i >= 3)
            {
                Array.Copy(tail, (i - 3) * bank.ControlCount, slice, 0, slice.Length);
                Expect(Convert.ToBase64String(Bytes(slice)) == Convert.ToBase64String(Bytes(one)), "range weights of agent " + i);
            }
        }
        // The C call itself (mien_crowd_weights): a stride below the control count or a
        // first agent past the end copies nothing.
        var untouched = new float[5 * bank.ControlCount];
        for (int i = 0; i < untouched.Length; ++i) untouched[i] = -1;
        Expect((int)Native.mien_crowd_weights(crowd.Handle, UIntPtr.Zero, (UIntPtr)5, ref untouched[0], (UIntPtr)(bank.ControlCount - 1)) == 0,
               "a short stride copies no agent");
        Expect((int)Native.mien_crowd_weights(crowd.Handle, (UIntPtr)5, (UIntPtr)1, ref untouched[0], (UIntPtr)bank.ControlCount) == 0,
               "first past the end copies no agent");
        Expect(Array.TrueForAll(untouched, x => x == -1), "nothing written");
        try { crowd.CopyWeights(new float[bank.ControlCount]); Expect(false, "a short crowd buffer refused"); }
        catch (MienException e) { Expect(e.Status == Status.InvalidArgument, "short crowd buffer"); }
        // Disposing the bank first: its children keep it alive; they still work.
        bank.Dispose();
        face.Update(0.1f);
        Expect(face.Weights.Length == bank.ControlCount, "the face outlives the disposed bank's wrapper");
        crowd.Dispose();
        face.Dispose();
        try { face.Update(0.1f); Expect(false, "a disposed expresser refused"); }
        catch (ObjectDisposedException) { }
        try { face.Update(0.1f, new float[bank.ControlCount]); Expect(false, "a disposed expresser refused the fused call"); }
        catch (ObjectDisposedException) { }
        try { face.CopyWeights(new float[bank.ControlCount]); Expect(false, "a disposed expresser refused the copy"); }
        catch (ObjectDisposedException) { }
        foreach (var s in singles) s.Dispose();
        happy.Dispose();
        rig.Dispose();
        Console.Out.Write("api: ok\n");
        return 0;
    }

    static byte[] Bytes(float[] v)
    {
        var b = new byte[v.Length * 4];
        Buffer.BlockCopy(v, 0, b, 0, b.Length);
        return b;
    }

    // ns per agent-frame of update + weights copy, mid-transition as bench/runtime_bench.cpp's
    // BM_CApiUpdateCopy (dt = 0 keeps the point fixed), the median of 9 runs of N: as one
    // call (Update(dt, weights): mien_update_weights) and as two (Update, CopyWeights).
    static int Bench(string bankPath, int n)
    {
        using (var bank = Bank.Open(File.ReadAllBytes(bankPath)))
        using (var face = bank.CreateExpresser(new ExpresserSettings { Seed = 7 }))
        {
            var w = new float[bank.ControlCount];
            face.Express(Emotion.Happiness, 0.8f);
            for (int i = 0; i < 60; ++i) face.Update(1f / 60f);
            face.Express(Emotion.Anger, 0.8f);
            face.Update(0.1f);
            var runs = new double[9];
            for (int k = 0; k < runs.Length; ++k)
            {
                var sw = Stopwatch.StartNew();
                for (int i = 0; i < n; ++i) face.Update(0f, w);
                runs[k] = sw.Elapsed.TotalMilliseconds * 1e6 / n;
            }
            Array.Sort(runs);
            Console.Out.Write(string.Format(CultureInfo.InvariantCulture, "csharp update+copy: {0:F1} ns\n", runs[4]));
            for (int k = 0; k < runs.Length; ++k)
            {
                var sw = Stopwatch.StartNew();
                for (int i = 0; i < n; ++i) { face.Update(0f); face.CopyWeights(w); }
                runs[k] = sw.Elapsed.TotalMilliseconds * 1e6 / n;
            }
            Array.Sort(runs);
            Console.Out.Write(string.Format(CultureInfo.InvariantCulture, "csharp update, copy (two calls): {0:F1} ns\n", runs[4]));
            // What the binding adds to the bare P/Invoke of the one call (no checks, the
            // pointer at hand): the two timed in turn, the median of the 9 ratios.
            IntPtr raw = face.Handle.DangerousGetHandle();
            var ratios = new double[9];
            for (int k = 0; k < ratios.Length; ++k)
            {
                var sw = Stopwatch.StartNew();
                for (int i = 0; i < n; ++i) face.Update(0f, w);
                double binding = sw.Elapsed.TotalMilliseconds;
                sw = Stopwatch.StartNew();
                for (int i = 0; i < n; ++i) Native.mien_update_weights_raw(raw, 0f, ref w[0], (UIntPtr)w.Length);
                ratios[k] = binding / sw.Elapsed.TotalMilliseconds;
            }
            Array.Sort(ratios);
            Console.Out.Write(string.Format(CultureInfo.InvariantCulture, "csharp Update(dt, weights) over its bare P/Invoke: {0:F2} x\n", ratios[4]));
            // One empty call (mien_abi_version): the cost of a P/Invoke transition alone.
            uint sum = 0;
            for (int k = 0; k < runs.Length; ++k)
            {
                var sw = Stopwatch.StartNew();
                for (int i = 0; i < n; ++i) sum += Library.AbiVersion;
                runs[k] = sw.Elapsed.TotalMilliseconds * 1e6 / n;
            }
            Array.Sort(runs);
            Console.Out.Write(string.Format(CultureInfo.InvariantCulture, "csharp empty call: {0:F1} ns ({1})\n", runs[4], sum > 0 ? "ok" : "?"));
            // A frame of 1,000 agents with the living face, as replay.c --bench.
            var emotions = new[] { Emotion.Happiness, Emotion.Sadness, Emotion.Anger, Emotion.Fear, Emotion.Surprise, Emotion.Disgust };
            using (var crowd = bank.CreateCrowd(1000, new ExpresserSettings { Seed = 100, AfterPlay = AfterPlay.Loop, LivelinessEnabled = true }))
            {
                for (int i = 0; i < 1000; ++i) crowd[i].Express(emotions[i % 6], 0.5f + 0.5f * (float)((i * 7919) % 100) / 100.0f);
                for (int f = 0; f < 120; ++f) crowd.Update(1f / 60f);
                var all = new float[1000 * bank.ControlCount];
                for (int k = 0; k < runs.Length; ++k)
                {
                    var sw = Stopwatch.StartNew();
                    for (int f = 0; f < 100; ++f) { crowd.Update(1f / 60f); crowd.CopyWeights(all); }
                    runs[k] = sw.Elapsed.TotalMilliseconds * 1e3 / 100;
                }
                Array.Sort(runs);
                Console.Out.Write(string.Format(CultureInfo.InvariantCulture, "csharp crowd frame, 1000 agents: {0:F1} us\n", runs[4]));
            }
        }
        return 0;
    }

    static int Main(string[] args)
    {
        if (args.Length >= 1 && args[0] == "--open") { var f = new string[args.Length - 1]; Array.Copy(args, 1, f, 0, f.Length); return Open(f); }
        if (args.Length == 3 && args[0] == "--hostile") return Hostile(args[1], args[2]);
        if (args.Length == 2 && args[0] == "--api") return Api(args[1]);
        if (args.Length == 3 && args[0] == "--bench") return Bench(args[1], int.Parse(args[2]));
        if (args.Length == 2) return Play(args[0], args[1]);
        Console.Error.WriteLine("usage: MienReplay.exe BANK SCRIPT | --open FILE... | --hostile BANK DIR | --api BANK | --bench BANK N");
        return 2;
    }
}
