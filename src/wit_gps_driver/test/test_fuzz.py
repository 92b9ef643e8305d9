"""Property-based fuzzing of the stream decoder: never an exception, never a bad checksum."""

from hypothesis import given, settings
from hypothesis import strategies as st

from wit_gps_driver.core import protocol as p

RECORDS = [
    p.LonLat(-81.2, 34.05),
    p.Satellites(9, 1.0, 0.9, 1.2),
    p.Angles(0.1, 0.2, 0.3, 1),
    p.GpsMotion(100.0, 45.0, 3.0),
    p.UtcTime(2026, 1, 2, 3, 4, 5, 6),
]


@settings(max_examples=300, deadline=None)
@given(st.binary(max_size=400), st.integers(1, 50))
def test_random_bytes_never_raise(data, chunk):
    dec = p.StreamDecoder()
    for i in range(0, len(data), chunk):
        for rec in dec.feed(data[i : i + chunk]):
            assert type(rec).__name__ in {c.__name__ for c in p.Packet.__args__}


@settings(max_examples=300, deadline=None)
@given(
    st.lists(st.sampled_from(range(len(RECORDS))), min_size=1, max_size=20),
    st.lists(st.tuples(st.integers(0, 10_000), st.integers(0, 7)), max_size=10),
    st.lists(st.integers(0, 10_000), max_size=5),
)
def test_flipped_and_truncated_packets_are_never_accepted(order, flips, cuts):
    clean = b''.join(p.encode_record(RECORDS[i]) for i in order)
    data = bytearray(clean)
    for pos, bit in flips:
        if data:
            data[pos % len(data)] ^= 1 << bit
    for pos in sorted(cuts, reverse=True):
        if data:
            del data[pos % len(data)]
    dec = p.StreamDecoder()
    out = dec.feed(bytes(data))
    # every accepted packet is an intact 11-byte run of the damaged stream with a good sum
    packets = [
        bytes(data[i : i + 11])
        for i in range(len(data) - 10)
        if data[i] == 0x55 and p.checksum(data[i : i + 11]) == data[i + 10] and 0x50 <= data[i + 1] <= 0x5A
    ]
    decoded = {p.decode(pk) for pk in packets}
    assert all(r in decoded for r in out)
    assert dec.good == len(out) <= len(order) + len(flips) + len(cuts) + len(packets)
    if not flips and not cuts:
        assert out == [p.decode(p.encode_record(RECORDS[i])) for i in order] and dec.bad == 0
