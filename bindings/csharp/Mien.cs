// Mien.cs — C# binding of mien's C API (mien/mien.h): P/Invoke over the native library
// (libmien.so / mien.dll / libmien.dylib, "mien" to DllImport), SafeHandles for the bank,
// expressers, crowds and rig maps, Span<float> or arrays for weights, MienException with
// the runtime's one-line messages. One file, no unsafe code, C# 7.2 (Unity, .NET, mono).
//
//   var bank = Mien.Bank.Open(File.ReadAllBytes("agent.mienbank"));
//   var face = bank.CreateExpresser(new Mien.ExpresserSettings { Seed = 7 });
//   face.Express(Mien.Emotion.Anger, 0.7f);
//   // every frame: no allocation
//   face.Update(Time.deltaTime);
//   face.CopyWeights(weights);            // float[] or Span<float>, one per bank control
//
// Lifetimes are the C API's, kept by the handles: a bank stays alive while an expresser,
// crowd or rig map made from it does (each holds a reference on the bank's handle), and a
// crowd while one of its agents does. Dispose() frees as soon as nothing else needs it.
using System;
using System.Runtime.InteropServices;
using System.Text;

namespace Mien
{
    /// <summary>mien.h's mien_status: MIEN_OK or what went wrong.</summary>
    public enum Status
    {
        Ok = 0, Empty = 1, Truncated = 2, Foreign = 3, Corrupt = 4, ChecksumMismatch = 5,
        UnsupportedVersion = 6, Invalid = 7, CapacityExceeded = 8, InvalidArgument = 9, OutOfMemory = 64,
    }

    /// <summary>Values of the bank format (schemas/bank.fbs).</summary>
    public enum Emotion { Neutral = 0, Happiness = 1, Sadness = 2, Anger = 3, Fear = 4, Surprise = 5, Disgust = 6 }

    public enum Region { Brows = 0, Lids = 1, MidFace = 2, Mouth = 3, Turns = 4 }

    public enum AfterPlay { Hold = 0, Loop = 1, Relax = 2 }

    public enum ExpressStatus { Ok = 0, NoVariant = 1, IntensityClamped = 2, NoFreeSlot = 3, InvalidArgument = 4 }

    public enum Phase { Rest = 0, Play = 1, Hold = 2, Relax = 3 }

    /// <summary>Thrown when a call fails: Message is the runtime's one line.</summary>
    public sealed class MienException : Exception
    {
        public Status Status { get; }
        public MienException(Status status, string message) : base(message) { Status = status; }
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct ExpressResult
    {
        public ExpressStatus Status;
        /// <summary>What the face now shows.</summary>
        public Emotion Emotion;
        /// <summary>Index within the emotion's variants, -1 if none.</summary>
        public int Variant;
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct Timing
    {
        public float Fps;
        public ushort FramesPerKey;
        public ushort HoldFrames;
    }

    /// <summary>mien_liveliness_options (defaults: LivelinessSettings.Default).</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct LivelinessSettings
    {
        public int Enabled;
        public float Blink, Gaze, Breathing, HeadMotion, Stillness, BreathsPerMinute;
        public float EyeYawDegrees, EyePitchDegrees, HeadYawDegrees, HeadPitchDegrees;

        public static LivelinessSettings Default => ExpresserSettings.Default.Liveliness;
    }

    /// <summary>mien_expresser_options. Start from ExpresserSettings.Default (the runtime's
    /// defaults); `new ExpresserSettings { Seed = 7 }` also starts from them.</summary>
    public struct ExpresserSettings
    {
        public ulong Seed;
        public float? TransitionSeconds, RelaxSeconds, MaxGain, RatingPreference, IntensityWidth;
        public AfterPlay? AfterPlay;
        public bool? LivelinessEnabled;
        /// <summary>Every living-face dial; when set, LivelinessEnabled is ignored.</summary>
        public LivelinessSettings? LivelinessDials;

        public static ExpresserSettings Default => new ExpresserSettings();

        public LivelinessSettings Liveliness => ToNative().liveliness;

        internal Native.Options ToNative()
        {
            Native.mien_expresser_options_init(out Native.Options o);
            o.seed = Seed;
            if (TransitionSeconds.HasValue) o.transition_seconds = TransitionSeconds.Value;
            if (AfterPlay.HasValue) o.after_play = (int)AfterPlay.Value;
            if (RelaxSeconds.HasValue) o.relax_seconds = RelaxSeconds.Value;
            if (MaxGain.HasValue) o.max_gain = MaxGain.Value;
            if (RatingPreference.HasValue) o.rating_preference = RatingPreference.Value;
            if (IntensityWidth.HasValue) o.intensity_width = IntensityWidth.Value;
            if (LivelinessDials.HasValue) o.liveliness = LivelinessDials.Value;
            else if (LivelinessEnabled.HasValue) o.liveliness.Enabled = LivelinessEnabled.Value ? 1 : 0;
            return o;
        }
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct LivelinessStatus
    {
        public uint Blinks;
        public int Blinking, EyeContact;
        public float EyeYaw, EyePitch, HeadYaw, HeadPitch;
    }

    /// <summary>One user mapping row: control From drives rig target To at Weight.</summary>
    public struct MappingRow
    {
        public string From, To;
        public float Weight;
        public MappingRow(string from, string to, float weight) { From = from; To = to; Weight = weight; }
    }

    [System.Security.SuppressUnmanagedCodeSecurity]
    internal static class Native
    {
        const string Lib = "mien";

        [StructLayout(LayoutKind.Sequential)]
        internal struct Error
        {
            public Status code;
            [MarshalAs(UnmanagedType.ByValArray, SizeConst = 192)] public byte[] message;
        }

        [StructLayout(LayoutKind.Sequential)]
        internal struct Options
        {
            public ulong seed;
            public float transition_seconds;
            public int after_play;
            public float relax_seconds, max_gain, rating_preference, intensity_width;
            public LivelinessSettings liveliness;
        }

        [StructLayout(LayoutKind.Sequential)]
        internal struct RigMapOptions
        {
            public int arkit, expand_composites;
            public IntPtr user_rows;
            public UIntPtr user_row_count;
        }

        [DllImport(Lib)] internal static extern uint mien_abi_version();
        [DllImport(Lib)] internal static extern IntPtr mien_version();
        [DllImport(Lib)] internal static extern IntPtr mien_status_name(int status);

        [DllImport(Lib)] internal static extern Status mien_bank_open(IntPtr data, UIntPtr size, out IntPtr bank, out Error error);
        [DllImport(Lib)] internal static extern void mien_bank_close(IntPtr bank);
        [DllImport(Lib)] internal static extern UIntPtr mien_bank_control_count(BankHandle bank);
        [DllImport(Lib)] internal static extern UIntPtr mien_bank_control_name(BankHandle bank, UIntPtr index, byte[] buffer, UIntPtr capacity);
        [DllImport(Lib)] internal static extern Status mien_bank_variant_count(BankHandle bank, int emotion, out UIntPtr count);
        [DllImport(Lib)] internal static extern Timing mien_bank_timing(BankHandle bank);

        [DllImport(Lib)] internal static extern void mien_expresser_options_init(out Options options);
        [DllImport(Lib)] internal static extern Status mien_expresser_create(BankHandle bank, ref Options options, out IntPtr e, out Error error);
        [DllImport(Lib)] internal static extern void mien_expresser_destroy(IntPtr e);
        [DllImport(Lib)] internal static extern ExpressResult mien_express(ExpresserHandle e, int emotion, float intensity);
        [DllImport(Lib)] internal static extern ExpressResult mien_blend(ExpresserHandle e, int emotion, float intensity, float fade);
        [DllImport(Lib)] internal static extern Status mien_blend_amount(ExpresserHandle e, int emotion, out float amount);
        [DllImport(Lib)] internal static extern Status mien_drive(ExpresserHandle e, UIntPtr control, float amount, float seconds, out Error error);
        [DllImport(Lib)] internal static extern Status mien_set_region_gain(ExpresserHandle e, int region, float gain, float seconds);
        [DllImport(Lib)] internal static extern Status mien_give_region(ExpresserHandle e, int region);
        [DllImport(Lib)] internal static extern Status mien_claim_region(ExpresserHandle e, int region);
        [DllImport(Lib)] internal static extern void mien_look_at(ExpresserHandle e, float yaw, float pitch);
        [DllImport(Lib)] internal static extern void mien_look_ahead(ExpresserHandle e);
        [DllImport(Lib)] internal static extern void mien_set_speaking(ExpresserHandle e, int speaking);
        [DllImport(Lib)] internal static extern Status mien_set_liveliness(ExpresserHandle e, ref LivelinessSettings o, out Error error);
        [DllImport(Lib)] internal static extern LivelinessStatus mien_liveliness(ExpresserHandle e);
        [DllImport(Lib)] internal static extern void mien_update(ExpresserHandle e, float dt);
        [DllImport(Lib)] internal static extern UIntPtr mien_weights(ExpresserHandle e, ref float output, UIntPtr capacity);
        // The per-frame calls take the raw pointer: marshalling a SafeHandle costs two
        // interlocked reference-count changes per call (Expresser keeps the pointer).
        [DllImport(Lib, EntryPoint = "mien_update")] internal static extern void mien_update_raw(IntPtr e, float dt);
        [DllImport(Lib, EntryPoint = "mien_weights")] internal static extern UIntPtr mien_weights_raw(IntPtr e, ref float output, UIntPtr capacity);
        [DllImport(Lib, EntryPoint = "mien_update_weights")] internal static extern UIntPtr mien_update_weights_raw(IntPtr e, float dt, ref float output, UIntPtr capacity);
        [DllImport(Lib)] internal static extern Emotion mien_expresser_emotion(ExpresserHandle e);
        [DllImport(Lib)] internal static extern int mien_expresser_variant(ExpresserHandle e);
        [DllImport(Lib)] internal static extern Phase mien_expresser_phase(ExpresserHandle e);

        [DllImport(Lib)] internal static extern Status mien_crowd_create(BankHandle bank, UIntPtr count, ref Options options, out IntPtr crowd, out Error error);
        [DllImport(Lib)] internal static extern void mien_crowd_destroy(IntPtr crowd);
        [DllImport(Lib)] internal static extern IntPtr mien_crowd_agent(CrowdHandle crowd, UIntPtr index);
        [DllImport(Lib)] internal static extern void mien_crowd_update(CrowdHandle crowd, UIntPtr first, UIntPtr count, float dt);
        [DllImport(Lib)] internal static extern UIntPtr mien_crowd_weights(CrowdHandle crowd, UIntPtr first, UIntPtr count, ref float output, UIntPtr stride);

        [DllImport(Lib)] internal static extern void mien_rig_map_options_init(out RigMapOptions options);
        [DllImport(Lib)] internal static extern Status mien_rig_map_build(BankHandle bank, IntPtr[] names, UIntPtr count, ref RigMapOptions options, out IntPtr map, out Error error);
        [DllImport(Lib)] internal static extern void mien_rig_map_destroy(IntPtr map);
        [DllImport(Lib)] internal static extern UIntPtr mien_rig_map_target_count(RigMapHandle map);
        [DllImport(Lib)] internal static extern UIntPtr mien_rig_map_unmapped_controls(RigMapHandle map, ushort[] output, UIntPtr capacity);
        [DllImport(Lib)] internal static extern UIntPtr mien_rig_map_undriven_targets(RigMapHandle map, ushort[] output, UIntPtr capacity);
        [DllImport(Lib)] internal static extern Status mien_rig_map_apply(RigMapHandle map, ref float controls, UIntPtr controlCount, ref float targets, UIntPtr targetCount);

        internal static string Utf8(IntPtr p)
        {
            if (p == IntPtr.Zero) return "";
            int n = 0;
            while (Marshal.ReadByte(p, n) != 0) ++n;
            var bytes = new byte[n];
            Marshal.Copy(p, bytes, 0, n);
            return Encoding.UTF8.GetString(bytes);
        }

        internal static IntPtr AllocUtf8(string s)
        {
            var bytes = Encoding.UTF8.GetBytes(s ?? "");
            var p = Marshal.AllocHGlobal(bytes.Length + 1);
            Marshal.Copy(bytes, 0, p, bytes.Length);
            Marshal.WriteByte(p, bytes.Length, 0);
            return p;
        }

        internal static string StatusName(Status s) => Utf8(mien_status_name((int)s));

        internal static void Check(Status status, ref Error error)
        {
            if (status == Status.Ok) return;
            int n = 0;
            var m = error.message ?? Array.Empty<byte>();
            while (n < m.Length && m[n] != 0) ++n;
            var text = n > 0 ? Encoding.UTF8.GetString(m, 0, n) : StatusName(status);
            throw new MienException(status, text);
        }

        internal static void Check(Status status, string what)
        {
            if (status != Status.Ok) throw new MienException(status, what);
        }
    }

    // ---- handles -------------------------------------------------------------------------

    /// <summary>A mien_bank and the unmanaged copy of its bytes (which must outlive it).</summary>
    public sealed class BankHandle : SafeHandle
    {
        internal IntPtr Data;
        internal BankHandle() : base(IntPtr.Zero, true) { }
        public override bool IsInvalid => handle == IntPtr.Zero;
        internal void Set(IntPtr h) => SetHandle(h);
        protected override bool ReleaseHandle()
        {
            Native.mien_bank_close(handle);
            if (Data != IntPtr.Zero) Marshal.FreeHGlobal(Data);
            Data = IntPtr.Zero;
            return true;
        }
    }

    /// <summary>A handle holding a reference on the handle it was made from (the bank or
    /// the crowd), released when it is.</summary>
    public abstract class ChildHandle : SafeHandle
    {
        SafeHandle parent;
        // ownsHandle is always true so that ReleaseHandle runs and releases the parent; Owns says
        // whether the native object is this handle's to free (a crowd's agent is the crowd's).
        internal ChildHandle(bool owns) : base(IntPtr.Zero, true) { Owns = owns; }
        internal bool Owns;
        public override bool IsInvalid => handle == IntPtr.Zero;
        internal void Set(IntPtr h, SafeHandle of)
        {
            bool added = false;
            of.DangerousAddRef(ref added);
            parent = of;
            SetHandle(h);
        }
        protected abstract void Free(IntPtr h);
        protected override bool ReleaseHandle()
        {
            if (Owns) Free(handle);
            parent?.DangerousRelease();
            parent = null;
            return true;
        }
    }

    public sealed class ExpresserHandle : ChildHandle
    {
        internal ExpresserHandle(bool owns = true) : base(owns) { }
        protected override void Free(IntPtr h) => Native.mien_expresser_destroy(h);
    }

    public sealed class CrowdHandle : ChildHandle
    {
        internal CrowdHandle() : base(true) { }
        protected override void Free(IntPtr h) => Native.mien_crowd_destroy(h);
    }

    public sealed class RigMapHandle : ChildHandle
    {
        internal RigMapHandle() : base(true) { }
        protected override void Free(IntPtr h) => Native.mien_rig_map_destroy(h);
    }

    // ---- the API ---------------------------------------------------------------------------

    public static class Library
    {
        /// <summary>MIEN_ABI_VERSION this binding was written for; compare with AbiVersion.</summary>
        public const uint ExpectedAbiVersion = 2;
        public static uint AbiVersion => Native.mien_abi_version();
        public static string Version => Native.Utf8(Native.mien_version());
    }

    public sealed class Bank : IDisposable
    {
        internal readonly BankHandle Handle;
        public readonly string[] Controls;
        public readonly Timing Timing;

        Bank(BankHandle h)
        {
            Handle = h;
            int n = (int)Native.mien_bank_control_count(h);
            Controls = new string[n];
            var buf = new byte[256];
            for (int c = 0; c < n; ++c)
            {
                int len = (int)Native.mien_bank_control_name(h, (UIntPtr)c, buf, (UIntPtr)buf.Length);
                Controls[c] = Encoding.UTF8.GetString(buf, 0, Math.Min(len, buf.Length - 1));
            }
            Timing = Native.mien_bank_timing(h);
        }

        /// <summary>Verifies and opens a bank; the bytes are copied (8-byte aligned) and
        /// may be reused. Throws MienException with the runtime's message.</summary>
        public static Bank Open(ReadOnlySpan<byte> bytes)
        {
            if (Native.mien_abi_version() != Library.ExpectedAbiVersion)
                throw new MienException(Status.UnsupportedVersion,
                    $"the native mien library is ABI {Native.mien_abi_version()}, this binding ABI {Library.ExpectedAbiVersion}");
            var h = new BankHandle();
            IntPtr data = Marshal.AllocHGlobal(Math.Max(bytes.Length, 1));
            var copy = bytes.ToArray();
            Marshal.Copy(copy, 0, data, copy.Length);
            var status = Native.mien_bank_open(data, (UIntPtr)bytes.Length, out IntPtr bank, out Native.Error error);
            if (status != Status.Ok)
            {
                Marshal.FreeHGlobal(data);
                Native.Check(status, ref error);
            }
            h.Data = data;
            h.Set(bank);
            return new Bank(h);
        }

        public static Bank Open(byte[] bytes) => Open(new ReadOnlySpan<byte>(bytes));

        public int ControlCount => Controls.Length;

        public int FindControl(string name) => Array.IndexOf(Controls, name);

        public int VariantCount(Emotion emotion)
        {
            Native.Check(Native.mien_bank_variant_count(Handle, (int)emotion, out UIntPtr n), $"{emotion} is not an emotion");
            return (int)n;
        }

        public Expresser CreateExpresser(ExpresserSettings settings = default)
        {
            var o = settings.ToNative();
            var h = new ExpresserHandle();
            var status = Native.mien_expresser_create(Handle, ref o, out IntPtr e, out Native.Error error);
            Native.Check(status, ref error);
            h.Set(e, Handle);
            return new Expresser(h, ControlCount);
        }

        public Crowd CreateCrowd(int count, ExpresserSettings settings = default)
        {
            if (count < 0) throw new ArgumentOutOfRangeException(nameof(count));
            var o = settings.ToNative();
            var h = new CrowdHandle();
            var status = Native.mien_crowd_create(Handle, (UIntPtr)count, ref o, out IntPtr c, out Native.Error error);
            Native.Check(status, ref error);
            h.Set(c, Handle);
            return new Crowd(h, count, ControlCount);
        }

        /// <summary>The bank's controls onto a rig's targets, named in the rig's order (Unity:
        /// mesh.GetBlendShapeName(i) for i below mesh.blendShapeCount).</summary>
        public RigMap CreateRigMap(string[] targetNames, bool arkit = true, bool expandComposites = true,
                                   MappingRow[] rows = null)
        {
            if (targetNames == null) throw new ArgumentNullException(nameof(targetNames));
            var names = new IntPtr[targetNames.Length];
            rows = rows ?? Array.Empty<MappingRow>();
            int rowSize = IntPtr.Size * 2 + 4;
            rowSize = (rowSize + IntPtr.Size - 1) / IntPtr.Size * IntPtr.Size;
            IntPtr rowBlock = IntPtr.Zero;
            var strings = new System.Collections.Generic.List<IntPtr>();
            try
            {
                for (int i = 0; i < names.Length; ++i) strings.Add(names[i] = Native.AllocUtf8(targetNames[i]));
                if (rows.Length > 0)
                {
                    rowBlock = Marshal.AllocHGlobal(rowSize * rows.Length);
                    for (int r = 0; r < rows.Length; ++r)
                    {
                        IntPtr at = rowBlock + r * rowSize;
                        IntPtr from = Native.AllocUtf8(rows[r].From), to = Native.AllocUtf8(rows[r].To);
                        strings.Add(from);
                        strings.Add(to);
                        Marshal.WriteIntPtr(at, from);
                        Marshal.WriteIntPtr(at + IntPtr.Size, to);
                        Marshal.WriteInt32(at + 2 * IntPtr.Size, BitConverter.ToInt32(BitConverter.GetBytes(rows[r].Weight), 0));
                    }
                }
                Native.mien_rig_map_options_init(out Native.RigMapOptions o);
                o.arkit = arkit ? 1 : 0;
                o.expand_composites = expandComposites ? 1 : 0;
                o.user_rows = rowBlock;
                o.user_row_count = (UIntPtr)rows.Length;
                var h = new RigMapHandle();
                var status = Native.mien_rig_map_build(Handle, names, (UIntPtr)names.Length, ref o, out IntPtr map, out Native.Error error);
                Native.Check(status, ref error);
                h.Set(map, Handle);
                return new RigMap(h, this, targetNames);
            }
            finally
            {
                foreach (var p in strings) Marshal.FreeHGlobal(p);
                if (rowBlock != IntPtr.Zero) Marshal.FreeHGlobal(rowBlock);
            }
        }

        public void Dispose() => Handle.Dispose();
    }

    public sealed class Expresser : IDisposable
    {
        internal readonly ExpresserHandle Handle;
        public readonly int ControlCount;

        // The native pointer for the per-frame calls, read from the handle once: reading it
        // per call (IsClosed, DangerousGetHandle, GC.KeepAlive(Handle)) and a Span over the
        // caller's float[] made Update(dt, weights) about 1.35x its bare P/Invoke's time,
        // this about 1.2x (mono 6.8, MONO_THREADS_SUSPEND=preemptive; MienReplay.exe --bench
        // prints the ratio; under the default suspension the crossing hides the difference). A handle is used from one thread at a time (mien.h), so
        // Dispose, which clears it first, cannot race with these calls; GC.KeepAlive(this)
        // after each keeps the handle, and so the native expresser, alive through it.
        IntPtr raw;

        internal Expresser(ExpresserHandle h, int controls) { Handle = h; ControlCount = controls; raw = h.DangerousGetHandle(); }

        public ExpressResult Express(Emotion emotion, float intensity = 1f) => Native.mien_express(Handle, (int)emotion, intensity);
        public ExpressResult Blend(Emotion emotion, float intensity = 1f, float fadeSeconds = 0.3f) =>
            Native.mien_blend(Handle, (int)emotion, intensity, fadeSeconds);

        public float BlendAmount(Emotion emotion)
        {
            Native.Check(Native.mien_blend_amount(Handle, (int)emotion, out float a), $"{emotion} is not an emotion");
            return a;
        }

        public void Drive(int control, float amount, float seconds = 0f)
        {
            if (control < 0) throw new MienException(Status.InvalidArgument, $"control {control} is not a bank control");
            var status = Native.mien_drive(Handle, (UIntPtr)control, amount, seconds, out Native.Error error);
            Native.Check(status, ref error);
        }

        public void SetRegionGain(Region region, float gain, float seconds = 0f) =>
            Native.Check(Native.mien_set_region_gain(Handle, (int)region, gain, seconds), $"{region} is not a region");
        public void GiveRegion(Region region) => Native.Check(Native.mien_give_region(Handle, (int)region), $"{region} is not a region");
        public void ClaimRegion(Region region) => Native.Check(Native.mien_claim_region(Handle, (int)region), $"{region} is not a region");

        /// <summary>Degrees; the eyes lead, the head follows (with the living face on).</summary>
        public void LookAt(float yawDegrees, float pitchDegrees) => Native.mien_look_at(Handle, yawDegrees, pitchDegrees);
        public void LookAhead() => Native.mien_look_ahead(Handle);
        public void SetSpeaking(bool speaking) => Native.mien_set_speaking(Handle, speaking ? 1 : 0);

        public void SetLiveliness(LivelinessSettings settings)
        {
            var status = Native.mien_set_liveliness(Handle, ref settings, out Native.Error error);
            Native.Check(status, ref error);
        }

        public LivelinessStatus Liveliness => Native.mien_liveliness(Handle);
        public Emotion Emotion => Native.mien_expresser_emotion(Handle);
        public int Variant => Native.mien_expresser_variant(Handle);
        public Phase Phase => Native.mien_expresser_phase(Handle);

        /// <summary>Advances time by dt seconds and recomputes the weights. No allocation.</summary>
        public void Update(float dt)
        {
            Native.mien_update_raw(Raw(), dt);
            GC.KeepAlive(this);
        }

        IntPtr Raw()
        {
            var p = raw;
            if (p == IntPtr.Zero) throw new ObjectDisposedException(nameof(Expresser));
            return p;
        }

        /// <summary>Copies the weights (one per bank control, in [0,1]) into `output`, which
        /// must hold ControlCount floats. No allocation.</summary>
        public void CopyWeights(Span<float> output)
        {
            var p = Raw();
            Fits(output.Length);
            Native.mien_weights_raw(p, ref MemoryMarshal.GetReference(output), (UIntPtr)output.Length);
            GC.KeepAlive(this);
        }

        public void CopyWeights(float[] output)
        {
            var p = Raw();
            Fits(output.Length);
            Native.mien_weights_raw(p, ref output[0], (UIntPtr)output.Length);
            GC.KeepAlive(this);
        }

        /// <summary>Update(dt) then CopyWeights(output) in one native call
        /// (mien_update_weights): the per-frame call for one agent, one P/Invoke crossing
        /// instead of two. A short buffer is refused before time advances.</summary>
        public void Update(float dt, Span<float> output)
        {
            var p = Raw();
            Fits(output.Length);
            Native.mien_update_weights_raw(p, dt, ref MemoryMarshal.GetReference(output), (UIntPtr)output.Length);
            GC.KeepAlive(this);
        }

        public void Update(float dt, float[] output)
        {
            var p = Raw();
            Fits(output.Length);  // also: ControlCount >= 1 (a bank has controls), so output[0] exists
            Native.mien_update_weights_raw(p, dt, ref output[0], (UIntPtr)output.Length);
            GC.KeepAlive(this);
        }

        void Fits(int length)
        {
            if (length < ControlCount)
                throw new MienException(Status.InvalidArgument, $"the buffer holds {length} floats; the bank has {ControlCount} controls");
        }

        /// <summary>A new array of the weights (allocates: for tools, not for frames).</summary>
        public float[] Weights
        {
            get { var w = new float[ControlCount]; CopyWeights(w); return w; }
        }

        public void Dispose()
        {
            raw = IntPtr.Zero;
            Handle.Dispose();
        }
    }

    public sealed class Crowd : IDisposable
    {
        internal readonly CrowdHandle Handle;
        readonly Expresser[] agents;
        public readonly int ControlCount;

        internal Crowd(CrowdHandle h, int count, int controls)
        {
            Handle = h;
            ControlCount = controls;
            agents = new Expresser[count];
            for (int i = 0; i < count; ++i)
            {
                var a = new ExpresserHandle(false);
                a.Set(Native.mien_crowd_agent(h, (UIntPtr)i), h);  // the crowd owns the agent
                agents[i] = new Expresser(a, controls);
            }
        }

        public int Count => agents.Length;
        public Expresser this[int index] => agents[index];

        /// <summary>Updates agents [first, first + count) by dt (mien_crowd_update: SIMD across
        /// agents, bit-equal to updating each); disjoint ranges may run on different threads.</summary>
        public void Update(float dt, int first = 0, int count = int.MaxValue)
        {
            if (first < 0 || count < 0) throw new ArgumentOutOfRangeException(nameof(first));
            Native.mien_crowd_update(Handle, (UIntPtr)first, (UIntPtr)Math.Min(count, agents.Length), dt);
        }

        /// <summary>Copies agents [first, first + count)'s weights into `output`, agent
        /// first + i at [i * ControlCount, (i + 1) * ControlCount): one call for the range
        /// (mien_crowd_weights). Returns the number of agents copied. No allocation.</summary>
        public int CopyWeights(Span<float> output, int first = 0, int count = int.MaxValue)
        {
            if (first < 0 || count < 0) throw new ArgumentOutOfRangeException(nameof(first));
            int n = Math.Min(count, Math.Max(agents.Length - first, 0));
            if (n == 0) return 0;
            if (output.Length < n * ControlCount)
                throw new MienException(Status.InvalidArgument, $"the buffer holds {output.Length} floats; {n} agents need {n * ControlCount}");
            return (int)Native.mien_crowd_weights(Handle, (UIntPtr)first, (UIntPtr)n, ref MemoryMarshal.GetReference(output), (UIntPtr)ControlCount);
        }

        public void Dispose()
        {
            foreach (var a in agents) a.Dispose();
            Handle.Dispose();
        }
    }

    public sealed class RigMap : IDisposable
    {
        internal readonly RigMapHandle Handle;
        public readonly string[] Targets;
        public readonly string[] UnmappedControls;
        public readonly string[] UndrivenTargets;
        readonly float[] controls;

        internal RigMap(RigMapHandle h, Bank bank, string[] targets)
        {
            Handle = h;
            Targets = (string[])targets.Clone();
            controls = new float[Math.Max(bank.ControlCount, 1)];
            var u = new ushort[Math.Max(bank.ControlCount, 1)];
            int n = (int)Native.mien_rig_map_unmapped_controls(h, u, (UIntPtr)u.Length);
            UnmappedControls = new string[n];
            for (int i = 0; i < n; ++i) UnmappedControls[i] = bank.Controls[u[i]];
            var t = new ushort[Math.Max(targets.Length, 1)];
            n = (int)Native.mien_rig_map_undriven_targets(h, t, (UIntPtr)t.Length);
            UndrivenTargets = new string[n];
            for (int i = 0; i < n; ++i) UndrivenTargets[i] = targets[t[i]];
        }

        public int TargetCount => Targets.Length;

        /// <summary>targetWeights[t] = the map of controlWeights, in [0,1]. No allocation.</summary>
        public void Apply(ReadOnlySpan<float> controlWeights, Span<float> targetWeights)
        {
            if (controlWeights.Length == 0 || targetWeights.Length < TargetCount)
                throw new MienException(Status.InvalidArgument, $"buffers too short: {controlWeights.Length} controls, {targetWeights.Length} targets; the map needs {TargetCount} targets");
            var status = Native.mien_rig_map_apply(Handle, ref MemoryMarshal.GetReference(controlWeights), (UIntPtr)controlWeights.Length,
                ref MemoryMarshal.GetReference(targetWeights), (UIntPtr)targetWeights.Length);
            Native.Check(status, "the control weights are fewer than the bank's controls");
        }

        /// <summary>The expresser's current weights mapped onto the rig's targets. No allocation.</summary>
        public void Apply(Expresser face, Span<float> targetWeights)
        {
            face.CopyWeights(controls);
            Apply(new ReadOnlySpan<float>(controls), targetWeights);
        }

        public void Dispose() => Handle.Dispose();
    }
}
