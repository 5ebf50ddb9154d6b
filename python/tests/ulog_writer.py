"""A small PX4 ULog writer for the tests (the format: PX4's dev guide, "ULog File Format").

`write_fixture(path, layout)` writes a 30 s boat run: GPS in two instances of one topic, the
attitude quaternion, the actuator commands, a dropout, a logged warning. layout "new" is PX4
1.14+ (sensor_gps with latitude_deg double, actuator_motors/actuator_servos); "old" is earlier
PX4 (vehicle_gps_position with lat int32 1e-7 deg, actuator_outputs PWM). The values follow
`truth(t)`; test/log/ulog_test.cpp repeats these formulas for the checked-in copies in
test/log/data/ (regenerate: python3 python/tests/ulog_writer.py test/log/data).
"""
import math
import struct
import sys

_TYPES = {"int8_t": "b", "uint8_t": "B", "int16_t": "h", "uint16_t": "H", "int32_t": "i",
          "uint32_t": "I", "int64_t": "q", "uint64_t": "Q", "float": "f", "double": "d",
          "bool": "?", "char": "c"}


class ULogWriter:
    def __init__(self, start_us=0, incompat0=0):
        self.out = bytearray(b"ULog\x01\x12\x35\x01" + struct.pack("<Q", start_us))
        self.formats = {}  # name -> [(type, count, name)]
        self.ids = {}
        flags = bytes(8) + bytes([incompat0]) + bytes(7) + bytes(24)
        self._message("B", flags)

    def _message(self, kind, payload):
        self.out += struct.pack("<HB", len(payload), ord(kind)) + payload

    def format(self, name, fields):
        """fields: "type name" strings, as PX4 writes them ("float[4] q", "gps_extra_s extra")."""
        parsed = []
        for item in fields:
            type_, field = item.split(" ")
            count = 1
            if "[" in type_:
                type_, n = type_[:-1].split("[")
                count = int(n)
            parsed.append((type_, count, field))
        self.formats[name] = parsed
        self._message("F", (name + ":" + "".join(f + ";" for f in fields)).encode())

    def info(self, key, value):
        key = f"char[{len(value)}] {key}".encode()
        self._message("I", bytes([len(key)]) + key + value.encode())

    def parameter(self, name, value):
        key = f"int32_t {name}".encode()
        self._message("P", bytes([len(key)]) + key + struct.pack("<i", value))

    def subscribe(self, topic, multi_id):
        msg_id = len(self.ids)
        self.ids[(topic, multi_id)] = msg_id
        self._message("A", struct.pack("<BH", multi_id, msg_id) + topic.encode())

    def _pack(self, name, values, trailing=True):
        """The bytes of `name` from `values` (field -> value, nested: a dict); padding zeros.
        trailing=False leaves out trailing padding fields, as PX4's logger does."""
        fields = list(self.formats[name])
        if not trailing:
            while fields and fields[-1][2].startswith("_padding"):
                fields.pop()
        out = b""
        for type_, count, field in fields:
            value = values.get(field)
            for i in range(count):
                item = value[i] if count > 1 and value is not None else value
                if type_ in _TYPES:
                    if item is None:
                        item = b"\0" if type_ == "char" else 0
                    out += struct.pack("<" + _TYPES[type_], item)
                else:
                    out += self._pack(type_, item or {})
        return out

    def data(self, topic, multi_id, values):
        payload = self._pack(topic, values, trailing=False)
        self._message("D", struct.pack("<H", self.ids[(topic, multi_id)]) + payload)

    def logging(self, level, timestamp_us, text):
        self._message("L", bytes([ord(str(level))]) + struct.pack("<Q", timestamp_us) +
                      text.encode())

    def dropout(self, ms):
        self._message("O", struct.pack("<H", ms))

    def sync(self):
        self._message("S", bytes([0x2F, 0x73, 0x13, 0x20, 0x25, 0x0C, 0xBB, 0x12]))


# The fixture's run: boot time of the first sample, the UTC offset the GPS's time gives.
BOOT0_US = 2_000_000
UTC_OFFSET_US = 1_700_000_000_000_000 - BOOT0_US
DURATION_S = 30.0
GPS_HZ, ATTITUDE_HZ, COMMAND_HZ = 5, 10, 5
DROPOUT = (12.0, 12.4)  # s after BOOT0: no message of any topic
LAT0, LON0, SPEED, COURSE = 41.5, -71.3, 1.5, 30.0


def truth(t):
    """Position, heading and commands at t seconds after BOOT0_US."""
    north = SPEED * math.cos(math.radians(COURSE)) * t
    east = SPEED * math.sin(math.radians(COURSE)) * t
    lat = LAT0 + north / 111_320.0
    lon = LON0 + east / (111_320.0 * math.cos(math.radians(LAT0)))
    heading = (COURSE + 20.0 * math.sin(2 * math.pi * t / 20.0)) % 360.0
    throttle = 0.6 + 0.2 * math.sin(2 * math.pi * t / 15.0)  # -1..1
    rudder = 0.5 * math.sin(2 * math.pi * t / 20.0 + 1.0)
    return lat, lon, heading, throttle, rudder


def quaternion(heading_deg):
    """NED attitude with yaw = heading (roll = pitch = 0): w, x, y, z."""
    half = math.radians(heading_deg) / 2.0
    return [math.cos(half), 0.0, 0.0, math.sin(half)]


def times(hz, duration_s):
    out = []
    for k in range(int(round(duration_s * hz))):
        t = k / hz
        if not DROPOUT[0] <= t < DROPOUT[1]:
            out.append(t)
    return out


# The PX4 parameters that give the outputs' roles (docs/formats.md, "PX4 ULog"), per layout:
# "differential" is a control-allocation skid-steer boat (motor 1 left, motor 2 right);
# "pwm_roles" a PWM log whose throttle is on MAIN3 (motor 1) and rudder on MAIN6 (servo 1).
ROLE_PARAMETERS = {"differential": {"CA_AIRFRAME": 6},
                   "pwm_roles": {"CA_AIRFRAME": 5, "PWM_MAIN_FUNC1": 0, "PWM_MAIN_FUNC3": 101,
                                 "PWM_MAIN_FUNC6": 201, "PWM_AUX_FUNC1": 400}}
PWM_ROLE_OUTPUTS = (2, 5)  # output[] of PWM_MAIN_FUNC3 and PWM_MAIN_FUNC6


def write_fixture(path, layout, duration_s=DURATION_S):
    """layout: "new" (sensor_gps, actuator_motors/servos), "old" (vehicle_gps_position,
    actuator_outputs output[0], [1]), or one of ROLE_PARAMETERS' (their roles from parameters)."""
    differential, pwm_roles = layout == "differential", layout == "pwm_roles"
    new = layout == "new" or differential
    w = ULogWriter(start_us=BOOT0_US - 500_000)
    w.info("sys_name", "PX4")
    w.info("ver_hw", "JAIA_AIE_TEST")
    w.parameter("SYS_AUTOSTART", 50000)
    for name, value in ROLE_PARAMETERS.get(layout, {}).items():
        w.parameter(name, value)
    gps_topic = "sensor_gps" if new else "vehicle_gps_position"
    w.format("gps_extra_s", ["uint32_t device", "float[2] quality"])  # a nested type
    position = (["double latitude_deg", "double longitude_deg"] if new else
                ["int32_t lat", "int32_t lon"])
    w.format(gps_topic, ["uint64_t timestamp", "uint64_t time_utc_usec", "gps_extra_s extra",
                         *position, "float eph", "float hdop", "float vel_m_s", "float cog_rad",
                         "uint8_t fix_type", "bool vel_ned_valid", "uint8_t[2] _padding0",
                         "float[2] spare", "uint8_t[4] _padding1"])
    w.format("vehicle_attitude", ["uint64_t timestamp", "float[4] q", "uint8_t quat_reset_counter",
                                  "uint8_t[7] _padding0"])
    if new:
        w.format("actuator_motors", ["uint64_t timestamp", "float[12] control"])
        w.format("actuator_servos", ["uint64_t timestamp", "float[8] control"])
    else:
        w.format("actuator_outputs", ["uint64_t timestamp", "uint32_t noutputs",
                                      "float[16] output"])
    w.subscribe(gps_topic, 0)
    w.subscribe(gps_topic, 1)  # a second receiver: never used by default
    w.subscribe("vehicle_attitude", 0)
    for topic in (["actuator_motors"] if differential else
                  ["actuator_motors", "actuator_servos"] if new else ["actuator_outputs"]):
        w.subscribe(topic, 0)

    events = []  # (t, order, callback) in time order, as the logger writes them
    for t in times(GPS_HZ, duration_s):
        events.append((t, 0, ("gps", t)))
    for t in times(ATTITUDE_HZ, duration_s):
        events.append((t, 1, ("attitude", t)))
    for t in times(COMMAND_HZ, duration_s):
        events.append((t, 2, ("command", t)))
    events.sort()
    dropped = False
    for t, _, (kind, _) in events:
        if not dropped and t >= DROPOUT[1]:
            w.dropout(int(round((DROPOUT[1] - DROPOUT[0]) * 1000)))
            w.sync()
            dropped = True
        us = BOOT0_US + int(round(t * 1e6))
        lat, lon, heading, throttle, rudder = truth(t)
        if kind == "gps":
            for instance, shift in ((0, 0.0), (1, 0.001)):
                position = ({"latitude_deg": lat + shift, "longitude_deg": lon + shift} if new
                            else {"lat": int(round((lat + shift) * 1e7)),
                                  "lon": int(round((lon + shift) * 1e7))})
                w.data(gps_topic, instance, {
                    "timestamp": us, "time_utc_usec": us + UTC_OFFSET_US,
                    "extra": {"device": 7 + instance, "quality": [1.0, 2.0]}, **position,
                    "eph": 2.5, "hdop": 0.9, "vel_m_s": SPEED, "cog_rad": math.radians(COURSE),
                    "fix_type": 3, "vel_ned_valid": True, "spare": [-1.0, -2.0]})
        elif kind == "attitude":
            w.data("vehicle_attitude", 0, {"timestamp": us, "q": quaternion(heading)})
        elif differential:  # left and right: a mean of throttle / 2, half a difference of rudder / 2
            w.data("actuator_motors", 0, {"timestamp": us, "control": [
                0.5 * (throttle + rudder), 0.5 * (throttle - rudder)] + [0.0] * 10})
        elif pwm_roles:
            output = [900.0] * 16  # the others: disarmed
            output[PWM_ROLE_OUTPUTS[0]] = 1500 + 500 * throttle
            output[PWM_ROLE_OUTPUTS[1]] = 1500 + 500 * rudder
            w.data("actuator_outputs", 0, {"timestamp": us, "noutputs": 8, "output": output})
        elif new:
            w.data("actuator_motors", 0, {"timestamp": us, "control": [throttle] + [0.0] * 11})
            w.data("actuator_servos", 0, {"timestamp": us, "control": [rudder] + [0.0] * 7})
        else:
            w.data("actuator_outputs", 0, {"timestamp": us, "noutputs": 2,
                                           "output": [1500 + 500 * throttle, 1500 + 500 * rudder]
                                           + [0.0] * 14})
        if kind == "gps" and abs(t - 5.0) < 1e-9:
            w.logging(4, us, "a test warning")
    with open(path, "wb") as f:
        f.write(w.out)


if __name__ == "__main__":
    # python3 python/tests/ulog_writer.py test/log/data [test/fuzz/seeds/ulog]
    for name in ("new", "old"):
        write_fixture(f"{sys.argv[1]}/ulog_{name}.ulg", name)
    if len(sys.argv) > 2:  # the fuzz seeds: 2 s of each layout, under libFuzzer's 16 KiB
        for name in ("new", "old"):
            write_fixture(f"{sys.argv[2]}/{name}_2s.ulg", name, duration_s=2.0)
