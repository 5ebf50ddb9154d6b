"""A small ArduPilot DataFlash (.bin) writer for the tests (docs/formats.md, "ArduPilot DataFlash").

Each message is `A3 95 <type>` and its fields packed little-endian; the file declares every
type's layout in an FMT message (type 128) before using it. Format characters and their scales
as ArduPilot's LogStructure.h defines them (c, C, e, E: value × 100; L: degrees × 1e7)."""
import math
import struct

STRUCT = {"b": "b", "B": "B", "M": "B", "h": "h", "H": "H", "i": "i", "I": "I", "f": "f",
          "d": "d", "n": "4s", "N": "16s", "Z": "64s", "c": "h", "C": "H", "e": "i", "E": "I",
          "L": "i", "q": "q", "Q": "Q"}
SCALE = {"c": 100, "C": 100, "e": 100, "E": 100, "L": 1e7}
FMT_TYPE = 128


class DataFlashWriter:
    def __init__(self):
        self.data = bytearray()
        self.types = {}
        self.define(FMT_TYPE, "FMT", "BBnNZ", "Type,Length,Name,Format,Columns")

    def define(self, type_id, name, fmt, columns):
        length = 3 + struct.calcsize("<" + "".join(STRUCT[c] for c in fmt))
        self.types[name] = (type_id, fmt, length)
        self.data += struct.pack("<BBBBB4s16s64s", 0xA3, 0x95, FMT_TYPE, type_id, length,
                                 name.encode(), fmt.encode(), columns.encode())

    def write(self, name, *values):
        type_id, fmt, _ = self.types[name]
        assert len(values) == len(fmt), name
        packed = []
        for c, v in zip(fmt, values):
            if c in SCALE:
                v = int(round(v * SCALE[c]))
            elif c in "nNZ":
                v = v.encode()
            packed.append(v)
        self.data += struct.pack("<BBB", 0xA3, 0x95, type_id)
        self.data += struct.pack("<" + "".join(STRUCT[c] for c in fmt), *packed)


# The GPS week and time of week of the fixture's first fix, and its boot time (µs).
GPS_WEEK, GPS_MS0, BOOT_US0 = 2350, 302_400_000, 20_000_000


def boat_log(att_format="QccccCCCCB", seconds=60.0):
    """A skid-steer boat (SERVO1 = throttle left, reversed; SERVO3 = throttle right) turning at a
    steady rate: GPS at 5 Hz (instance 0, and an instance 1 that readers must ignore), ATT at
    10 Hz, RCOU at 10 Hz, the parameters first. GPS messages are stamped 40 ms before the ATT
    written just ahead of them (a fix's own time), so times go backwards across types."""
    w = DataFlashWriter()
    w.define(129, "PARM", "QNff", "TimeUS,Name,Value,Default")
    w.define(130, "GPS", "QBBIHBcLLeffffB",
             "TimeUS,I,Status,GMS,GWk,NSats,HDop,Lat,Lng,Alt,Spd,GCrs,VZ,Yaw,U")
    w.define(131, "ATT", att_format,
             "TimeUS,DesRoll,Roll,DesPitch,Pitch,DesYaw,Yaw,ErrRP,ErrYaw,AEKF")
    w.define(132, "RCOU", "Q" + "H" * 14, "TimeUS," + ",".join(f"C{i}" for i in range(1, 15)))
    w.define(133, "MSG", "QZ", "TimeUS,Message")
    w.write("MSG", BOOT_US0 - 5000, "ArduRover V4.5.0 (fixture)")
    params = {"SERVO1_FUNCTION": 73, "SERVO3_FUNCTION": 74, "SERVO1_REVERSED": 1,
              "SERVO1_MIN": 1100, "SERVO1_MAX": 1900, "SERVO1_TRIM": 1510,
              "SERVO3_MIN": 1100, "SERVO3_MAX": 1900, "SERVO3_TRIM": 1490, "SERVO2_FUNCTION": 0}
    for name, value in params.items():
        w.write("PARM", BOOT_US0 - 4000, name, value, 0.0)
    lat0, lon0, speed, rate_dps = 63.44, 10.40, 1.5, 3.0
    north = east = 0.0
    for k in range(int(seconds * 10)):
        t_us = BOOT_US0 + k * 100_000
        t = k * 0.1
        yaw = (30.0 + rate_dps * t) % 360.0
        att = [t_us, 0.0, 1.5, 0.0, -0.5, yaw, yaw, 0.1, 0.2]
        w.write("ATT", *att, 1)
        # Left thruster reversed: its PWM falls as its thrust rises.
        thrust_l, thrust_r = 40.0 + 10.0 * math.sin(0.2 * t), 30.0 - 10.0 * math.sin(0.2 * t)
        pwm_l = int(round(1510 - thrust_l / 100 * 410))
        pwm_r = int(round(1490 + thrust_r / 100 * 410))
        w.write("RCOU", t_us + 2000, pwm_l, 1500, pwm_r, *([0] * 11))
        north += speed * 0.1 * math.cos(math.radians(yaw))
        east += speed * 0.1 * math.sin(math.radians(yaw))
        if k % 2 == 1:
            gps_us = t_us - 40_000
            gms = GPS_MS0 + (gps_us - BOOT_US0) // 1000
            lat = lat0 + north / 6_371_000 * 180 / math.pi
            lon = lon0 + east / (6_371_000 * math.cos(math.radians(lat0))) * 180 / math.pi
            status = 1 if k < 10 else 3  # no fix for the first second
            w.write("GPS", gps_us, 0, status, gms, GPS_WEEK, 12, 0.9, lat, lon, 12.5, speed,
                    yaw, 0.0, 0.0, 1)
            w.write("GPS", gps_us + 1000, 1, 3, gms, GPS_WEEK, 9, 2.5, lat + 1e-4, lon, 12.0,
                    speed, yaw, 0.0, 0.0, 1)
    return bytes(w.data)


def write_seeds(directory):
    """The fuzz target's seeds (scripts/fuzz.sh): short boat logs, one damaged. Prints their paths."""
    import pathlib
    out = pathlib.Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    damaged = bytearray(boat_log(seconds=2.0))
    damaged[len(damaged) // 2:len(damaged) // 2 + 40] = bytes(40)
    seeds = {"boat_centidegrees.bin": boat_log(seconds=2.0),
             "boat_float_att.bin": boat_log("QffffffffB", seconds=1.0),
             "boat_damaged_cut.bin": bytes(damaged[:-7])}
    for name, data in seeds.items():
        (out / name).write_bytes(data)
        print(out / name)


if __name__ == "__main__":
    import sys
    write_seeds(sys.argv[1])
