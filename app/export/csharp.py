"""The C# program, in the original VerletSim's shape: Point with Update and
Constraints, Stick, a Main loop, the console drawing. .NET's base library only.

Numbers that are not whole are written as their exact bits, with the decimal
beside them: Mono's compiler and double.Parse misread about one decimal
literal in a thousand by one bit (1.92379 among them), which the chaotic
square turns into a visible drift within a few hundred frames.
"""

from __future__ import annotations

import math
import struct
from string import Template
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from . import Blueprint

SUFFIX = "cs"
LABEL = "C#"
RUN = "mcs -r:System.Numerics {path} && mono {exe} --print 300"


def literal(value: float | int) -> str:
    """C# text for exactly this double."""
    value = float(value)
    negative_zero = value == 0.0 and math.copysign(1.0, value) < 0.0
    if value.is_integer() and abs(value) < 2.0 ** 53 and not negative_zero:
        return str(int(value))  # a whole number (not -0.0) converts to double exactly
    bits = struct.unpack("<Q", struct.pack("<d", value))[0]
    return f"Exact(0x{bits:016X}UL /* {value!r} */)"


def _pascal(name: str) -> str:
    return "".join(part.capitalize() for part in name.split("_"))


def _constant(name: str, value: float | int, help_text: str) -> str:
    if isinstance(value, int):
        return f"    public static readonly int {_pascal(name)} = {value}; // {help_text}"
    return f"    public static readonly double {_pascal(name)} = {literal(value)}; // {help_text}"


def render(bp: Blueprint) -> str:
    pinned = set(bp.pinned)
    return _TEMPLATE.substitute(
        bp.fields(literal),
        constants="\n".join(_constant(c.name, c.value, c.help) for c in bp.constants),
        points="".join(f"            new Point({literal(x)}, {literal(y)}, {str(i in pinned).lower()}),\n"
                       for i, (x, y) in enumerate(bp.points)),
        sticks="".join(f"            new Stick(Points[{a}], Points[{b}], {literal(rest)}),\n"
                       for a, b, rest in bp.sticks),
        shortest=SHORTEST,
        hypot=HYPOT,
    )


# Mono's and .NET Framework's "R" writes 15 digits or else 17, so 34.74337369372327
# comes out as 34.743373693723271: not the shortest. Burger & Dybvig's free-format
# algorithm (PLDI 1996) in exact integer arithmetic gives the shortest digits that
# read back as v, the closest of them to v, laid out as Python's repr.
SHORTEST = '''\
public static class ShortestText
{
    public static string Format(double v)
    {
        if (double.IsNaN(v)) return "nan";
        if (double.IsInfinity(v)) return v > 0 ? "inf" : "-inf";
        long bits = BitConverter.DoubleToInt64Bits(v);
        string sign = bits < 0 ? "-" : "";
        int biased = (int)((bits >> 52) & 0x7FF);
        long f = bits & 0xFFFFFFFFFFFFFL;
        if (biased == 0 && f == 0) return sign + "0.0";
        int e = biased == 0 ? -1074 : biased - 1075;
        if (biased != 0) f |= 1L << 52;
        // v = f * 2^e. r / s is v; mPlus / s and mMinus / s are the half-gaps
        // to the neighbouring doubles, so any decimal strictly inside reads back
        // as v (on the bounds too when f is even: ties round to even).
        bool even = (f & 1) == 0;
        bool closerBelow = biased > 1 && f == 1L << 52;
        BigInteger r, s, mPlus, mMinus;
        if (e >= 0)
        {
            BigInteger gap = BigInteger.One << e;
            r = new BigInteger(f) * gap * (closerBelow ? 4 : 2);
            s = closerBelow ? 4 : 2;
            mPlus = closerBelow ? gap * 2 : gap;
            mMinus = gap;
        }
        else
        {
            r = new BigInteger(f) * (closerBelow ? 4 : 2);
            s = BigInteger.One << ((closerBelow ? 2 : 1) - e);
            mPlus = closerBelow ? 2 : 1;
            mMinus = 1;
        }
        int k = (int)Math.Ceiling(Math.Log10(Math.Abs(v)) - 1e-10);  // right or one low
        if (k >= 0) s *= BigInteger.Pow(10, k);
        else
        {
            BigInteger scale = BigInteger.Pow(10, -k);
            r *= scale;
            mPlus *= scale;
            mMinus *= scale;
        }
        if (even ? r + mPlus >= s : r + mPlus > s)
        {
            s *= 10;
            k++;
        }
        var digits = new StringBuilder();
        while (true)
        {
            r *= 10;
            mPlus *= 10;
            mMinus *= 10;
            BigInteger rest;
            int d = (int)BigInteger.DivRem(r, s, out rest);
            r = rest;
            bool low = even ? r <= mMinus : r < mMinus;
            bool high = even ? r + mPlus >= s : r + mPlus > s;
            if (!low && !high)
            {
                digits.Append((char)('0' + d));
                continue;
            }
            int twice = (r * 2).CompareTo(s);
            bool down = low && (!high || twice < 0 || (twice == 0 && d % 2 == 0));
            digits.Append((char)('0' + (down ? d : d + 1)));
            return sign + Layout(digits.ToString(), k);
        }
    }

    // 0.digits * 10^point, as Python's repr lays it out.
    static string Layout(string digits, int point)
    {
        int n = digits.Length;
        if (-4 < point && point <= 16)
        {
            if (point <= 0) return "0." + new string('0', -point) + digits;
            if (point >= n) return digits + new string('0', point - n) + ".0";
            return digits.Substring(0, point) + "." + digits.Substring(point);
        }
        int exponent = point - 1;
        string mantissa = n == 1 ? digits : digits.Substring(0, 1) + "." + digits.Substring(1);
        return mantissa + "e" + (exponent < 0 ? "-" : "+")
            + Math.Abs(exponent).ToString("00", CultureInfo.InvariantCulture);
    }
}
'''

# CPython's math.hypot for two values (vector_norm in Modules/mathmodule.c,
# 3.10 to 3.11), operation for operation: the tear rule compares strains made
# with it.
HYPOT = '''\
public static class PythonMath
{
    // e with x = m * 2^e and 0.5 <= m < 1 (x > 0, finite)
    static int FrexpExponent(double x)
    {
        int e = 0;
        for (; x >= 1.0; x *= 0.5) e++;
        for (; x < 0.5; x *= 2.0) e--;
        return e;
    }

    static double PowerOfTwo(int k)
    {
        double p = 1.0;
        for (; k > 0; k--) p *= 2.0;
        for (; k < 0; k++) p *= 0.5;
        return p;
    }

    public static double Hypot(double a, double b)
    {
        const double T27 = 134217729.0;  // 2^27 + 1, Veltkamp-Dekker splitting
        a = Math.Abs(a);
        b = Math.Abs(b);
        double max = 0.0;
        if (a > max) max = a;
        if (b > max) max = b;
        if (double.IsPositiveInfinity(max)) return max;
        if (double.IsNaN(a) || double.IsNaN(b)) return double.NaN;
        if (max == 0.0) return max;
        int maxE = FrexpExponent(max);
        double csum = 1.0, frac1 = 0.0, frac2 = 0.0, frac3 = 0.0, x, t, hi, lo, oldcsum;
        if (maxE < -1023)  // 2^-maxE would overflow: divide by max instead
        {
            foreach (double v in new[] { a, b })
            {
                x = v / max;
                x = x * x;
                oldcsum = csum; csum += x; frac1 += (oldcsum - csum) + x;
            }
            return max * Math.Sqrt(csum - 1.0 + frac1);
        }
        double scale = PowerOfTwo(-maxE);
        foreach (double v in new[] { a, b })
        {
            x = v * scale;
            t = x * T27; hi = t - (t - x); lo = x - hi;
            x = hi * hi;
            oldcsum = csum; csum += x; frac1 += (oldcsum - csum) + x;
            x = 2.0 * hi * lo;
            oldcsum = csum; csum += x; frac2 += (oldcsum - csum) + x;
            frac3 += lo * lo;
        }
        double h = Math.Sqrt(csum - 1.0 + (frac1 + frac2 + frac3));
        x = h;
        t = x * T27; hi = t - (t - x); lo = x - hi;
        x = -hi * hi;
        oldcsum = csum; csum += x; frac1 += (oldcsum - csum) + x;
        x = -2.0 * hi * lo;
        oldcsum = csum; csum += x; frac2 += (oldcsum - csum) + x;
        x = -lo * lo;
        oldcsum = csum; csum += x; frac3 += (oldcsum - csum) + x;
        x = csum - 1.0 + (frac1 + frac2 + frac3);
        return (h + x / (2.0 * h)) / scale;
    }
}
'''

_TEMPLATE = Template('''\
// verlet-tui's "$scene" scene ($description), as one standalone program
// in the shape of the original VerletSim: Point, Stick, a Main loop.
//
//   mcs -r:System.Numerics sim.cs && mono sim.exe     animate it: arrow keys kick, q quits
//   mono sim.exe --print N    print N lines, line k the positions after frame k:
//                             x0 y0 x1 y1 ... (the shortest text that reads back exactly)
//   (.NET: put it in a console project and `dotnet run -- --print N`.)
//
// It steps exactly as verlet-tui's World does, operation for operation, so the
// printed numbers equal verlet-tui's bit for bit. Numbers that are not whole
// are written as their exact bits, the decimal beside them: Mono's compiler
// misreads about one decimal literal in a thousand by one bit.
using System;
using System.Collections.Generic;
using System.Globalization;
using System.Numerics;
using System.Text;
using System.Threading;

public class Point
{
    public double X, Y, OldX, OldY;  // velocity is never stored: it is X - OldX
    public double InvMass;           // 0 for a pinned point
    public double MovedX, MovedY;    // where its own motion took it: what goes into a bound

    public Point(double x, double y, bool pinned)
    {
        X = OldX = x;
        Y = OldY = y;
        InvMass = pinned ? 0.0 : 1.0;
    }

    public bool IsPinned { get { return InvMass == 0.0; } }

    public void Update(double damping, double gravityStep)
    {
        double x = X, y = Y;
        X = x + (x - OldX) * damping;
        Y = y + ((y - OldY) * damping + gravityStep * InvMass);
        OldX = x;
        OldY = y;
        MovedX = X;
        MovedY = Y;
    }

    // Floor (or ceiling), then one wall: a bounce rewrites the old position.
    // everyPass (Program.ClassicBounce 1) bounces on every pass that finds the
    // point outside, as the original; otherwise only while it moves outwards
    // faster than Program.RestingSpeed.
    public void Constraints(double right, double floor, double ceiling, bool everyPass, double cap)
    {
        if (IsPinned) return;
        double rest = Program.RestingSpeed;
        // The point's own motion goes into the bound, not the sticks' push.
        double y = Y;
        if (y > floor)
        {
            double speed = everyPass ? y - OldY : Math.Min(y, MovedY) - OldY;
            if (everyPass || speed > rest) OldY = floor + Bounced(speed, Program.Bounce, cap, everyPass);
            Y = floor;
        }
        else if (y < ceiling)
        {
            double speed = everyPass ? y - OldY : Math.Max(y, MovedY) - OldY;
            if (everyPass || speed < -rest) OldY = ceiling + Bounced(speed, Program.WallBounce, cap, everyPass);
            Y = ceiling;
        }
        double x = X;
        if (x > right)
        {
            double speed = everyPass ? x - OldX : Math.Min(x, MovedX) - OldX;
            if (everyPass || speed > rest) OldX = right + Bounced(speed, Program.WallBounce, cap, everyPass);
            X = right;
        }
        else if (x < 0.0)
        {
            double speed = everyPass ? x - OldX : Math.Max(x, MovedX) - OldX;
            if (everyPass || speed < -rest) OldX = Bounced(speed, Program.WallBounce, cap, everyPass);
            X = 0.0;
        }
    }

    // speed * bounce, gaining no speed beyond cap (no slower than it came,
    // unless hard: ClassicBounce 1, whose pushes would gain every pass).
    static double Bounced(double speed, double bounce, double cap, bool hard)
    {
        double output = speed * bounce;
        if (-cap <= output && output <= cap) return output;
        if (!hard && cap < Math.Abs(speed)) cap = Math.Abs(speed);
        return output > cap ? cap : output < -cap ? -cap : output;
    }
}

public class Stick
{
    public Point P1, P2;
    public double Length;  // the rest length
    public int Moving;     // 0 both ends (half the correction each), 1 only P2, 2 only P1
    public double Lambda;  // the XPBD multiplier, reset every substep

    public Stick(Point p1, Point p2, double length)
    {
        P1 = p1;
        P2 = p2;
        Length = length;
        Moving = p1.IsPinned ? 1 : p2.IsPinned ? 2 : 0;
    }

    public bool HasFreeEnd { get { return !P1.IsPinned || !P2.IsPinned; } }

    public void Update()
    {
        double xa = P1.X, ya = P1.Y, xb = P2.X, yb = P2.Y;
        double dx = xb - xa;
        double dy = yb - ya;
        double d = Math.Sqrt(dx * dx + dy * dy);
        if (d == 0.0) return;
        double half = (Length - d) / d * 0.5;
        double offX = dx * half;
        double offY = dy * half;
        if (Moving == 0)
        {
            P1.X = xa - offX;
            P1.Y = ya - offY;
            P2.X = xb + offX;
            P2.Y = yb + offY;
        }
        else if (Moving == 1)
        {
            P2.X = xb + offX + offX;
            P2.Y = yb + offY + offY;
        }
        else
        {
            P1.X = xa - offX - offX;
            P1.Y = ya - offY - offY;
        }
    }

    public void UpdateXpbd(double alphaTilde)
    {
        double dx = P2.X - P1.X;
        double dy = P2.Y - P1.Y;
        double d = Math.Sqrt(dx * dx + dy * dy);
        if (d == 0.0) return;
        double wa = P1.InvMass, wb = P2.InvMass;
        double lam = Lambda;
        double delta = (Length - d - alphaTilde * lam) / (wa + wb + alphaTilde);
        Lambda = lam + delta;
        double nx = dx / d * delta;
        double ny = dy / d * delta;
        P1.X -= nx * wa;
        P1.Y -= ny * wa;
        P2.X += nx * wb;
        P2.Y += ny * wb;
    }

    public double Strain()
    {
        return Length > 0 ? Math.Abs(PythonMath.Hypot(P2.X - P1.X, P2.Y - P1.Y) - Length) / Length : 0.0;
    }
}

public static class Program
{
    // The constants, as tuned in verlet-tui.
$constants

    // Damping ^ (1 / Substeps) as verlet-tui computes it (with C's pow): Math.Pow
    // can round it differently, so the exact value is written out for these
    // constants. Change Damping or Substeps and Math.Pow takes over.
    static readonly double SubstepDamping = Substeps == 1 ? Damping
        : Damping == $damping && Substeps == $substeps ? $substep_damping
        : Math.Pow(Damping, 1.0 / Substeps);

    const int Width = $width, Height = $height;  // the view in cells; y grows downwards
    static readonly double MaxSpeed = $max_speed;  // no bounce sends a point off faster, in cells a frame
    public static readonly double RestingSpeed = $resting_speed;  // with ClassicBounce 0, a contact this slow (cells a substep) does not bounce
    const int CeilingHeights = $ceiling_heights;  // a ceiling stands this many view heights up

    static readonly double Right = Width - 2, Floor = Height - 2, Ceiling = -(double)(Height * CeilingHeights);

    public static List<Point> Points;
    public static List<Stick> Sticks;
    public static List<Stick> Solver;  // the sticks with a free end, in creation order

    static double Exact(ulong bits)
    {
        return BitConverter.Int64BitsToDouble(unchecked((long)bits));
    }

    public static void Build()
    {
        Points = new List<Point>
        {
$points        };
        Sticks = new List<Stick>
        {
$sticks        };
        Solver = Sticks.FindAll(stick => stick.HasFreeEnd);
    }

    public static void Main(string[] args)
    {
        Build();
        int frames;
        if (args.Length == 2 && args[0] == "--print" && int.TryParse(args[1], out frames) && frames >= 0)
            PrintFrames(frames);
        else if (args.Length == 0)
            Animate();
        else
        {
            Console.Error.WriteLine("usage: mono sim.exe [--print N]");
            Environment.Exit(2);
        }
    }

    static void PrintFrames(int frames)
    {
        var output = new StringBuilder();
        for (int frame = 0; frame < frames; frame++)
        {
            Step();
            for (int i = 0; i < Points.Count; i++)
            {
                if (i > 0) output.Append(' ');
                output.Append(ShortestText.Format(Points[i].X)).Append(' ').Append(ShortestText.Format(Points[i].Y));
            }
            output.Append('\\n');
        }
        Console.Out.Write(output.ToString());
    }

    // About 30 frames a second, as the original; arrow keys kick, q quits.
    static void Animate()
    {
        Console.Clear();
        Console.CursorVisible = false;
        try
        {
            while (true)
            {
                while (!Console.IsInputRedirected && Console.KeyAvailable)
                {
                    ConsoleKey key = Console.ReadKey(true).Key;
                    if (key == ConsoleKey.Q || key == ConsoleKey.Escape) return;
                    if (key == ConsoleKey.RightArrow) KickAll(1, false);
                    if (key == ConsoleKey.LeftArrow) KickAll(-1, false);
                    if (key == ConsoleKey.UpArrow) KickAll(-1, true);
                }
                Step();
                Draw();
                Thread.Sleep(33);
            }
        }
        finally
        {
            Console.ResetColor();
            Console.CursorVisible = true;
            Console.WriteLine();
        }
    }

    // direction +1 is right (or down), -1 left (or up).
    public static void KickAll(int direction, bool vertical)
    {
        double amount = direction * Kick / Substeps;
        foreach (Point p in Points)
        {
            if (p.IsPinned) continue;
            if (vertical) p.OldY -= amount;
            else p.OldX -= amount;
        }
    }

    public static void Step()
    {
        double h = Timestep / Substeps;
        double cap = MaxSpeed / Substeps;
        bool everyPass = ClassicBounce == 1;
        for (int sub = 0; sub < Substeps; sub++)
        {
            foreach (Point p in Points) p.Update(SubstepDamping, Gravity * (h * h));
            bool xpbd = Compliance > 0.0;
            double alphaTilde = Compliance / (h * h);
            foreach (Stick stick in Solver) stick.Lambda = 0.0;
            for (int i = 0; i < Iterations; i++)
            {
                foreach (Stick stick in Solver)
                {
                    if (xpbd) stick.UpdateXpbd(alphaTilde);
                    else stick.Update();
                }
                foreach (Point p in Points) p.Constraints(Right, Floor, Ceiling, everyPass, cap);
            }
        }
        if (Tear > 0.0) TearSticks();
    }

    // Remove every stick stretched beyond Tear of its rest length.
    static void TearSticks()
    {
        var kept = new List<Stick>();
        foreach (Stick stick in Sticks)
            if (stick.Strain() <= Tear) kept.Add(stick);
        if (kept.Count == Sticks.Count) return;
        Sticks = kept;
        Solver = Sticks.FindAll(stick => stick.HasFreeEnd);
    }

    // The original's drawing: '.' along every stick, 'X' at every point.
    static void Draw()
    {
        var grid = new char[Height, Width];
        for (int y = 0; y < Height; y++)
            for (int x = 0; x < Width; x++) grid[y, x] = ' ';
        foreach (Stick stick in Sticks)
        {
            double dx = stick.P2.X - stick.P1.X, dy = stick.P2.Y - stick.P1.Y;
            int segments = (int)Math.Sqrt(dx * dx + dy * dy);
            for (int i = 1; i < segments; i++)
            {
                double t = (double)i / segments;
                int x = (int)Math.Round(stick.P1.X + dx * t);
                int y = (int)Math.Round(stick.P1.Y + dy * t);
                if (x >= 0 && x < Width && y >= 0 && y < Height) grid[y, x] = '.';
            }
        }
        foreach (Point p in Points)
            grid[(int)Math.Min(Math.Max(p.Y, 0), Height - 1), (int)Math.Min(Math.Max(p.X, 0), Width - 1)] = 'X';
        Console.SetCursorPosition(0, 0);
        for (int y = 0; y < Height; y++)
        {
            for (int x = 0; x < Width; x++)
            {
                Console.ForegroundColor = grid[y, x] == '.' ? ConsoleColor.DarkGray : ConsoleColor.White;
                Console.Write(grid[y, x]);
            }
            Console.WriteLine();
        }
        Console.ResetColor();
        Console.WriteLine("$scene: arrow keys kick, q quits");
    }
}

$shortest
$hypot''')
