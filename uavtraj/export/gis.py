"""Maps of a plan: RFC 7946 GeoJSON and KML 2.2 (Google Earth).

Each path is a LineString of ``[lon, lat, alt]`` positions, each threat a Point with its
range and a Polygon of its geodesic range circle (counter-clockwise exterior ring, closed).
Altitudes are [m AMSL]: home's altitude plus the waypoint's height above home (GeoJSON's
third coordinate is nominally above the WGS-84 ellipsoid; no geoid model is applied, so
it differs from AMSL by the local geoid undulation).  A 2-D path given no altitude has
``[lon, lat]`` positions in GeoJSON and ``clampToGround`` in KML (written with altitude 0).
"""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from typing import Any, Sequence

from .geo import GeoPath, GeoThreat

__all__ = ["KML_NS", "to_geojson", "to_kml"]

KML_NS = "http://www.opengis.net/kml/2.2"


def _positions(path: GeoPath) -> list[list[float]]:
    amsl = path.alt_amsl_m
    if amsl is None:
        return [[float(lo), float(la)] for la, lo in zip(path.lat, path.lon)]
    return [[float(lo), float(la), float(al)] for la, lo, al in zip(path.lat, path.lon, amsl)]


def to_geojson(paths: Sequence[GeoPath], threats: Sequence[GeoThreat] = ()) -> str:
    """An RFC 7946 FeatureCollection of the paths and the threats (see the module text)."""
    feats: list[dict[str, Any]] = []
    for p in paths:
        feats.append({"type": "Feature", "geometry": {"type": "LineString", "coordinates": _positions(p)},
                      "properties": {"name": p.name, "kind": "path", "waypoints": len(p.lat),
                                     "altitude": "none (2-D)" if p.alt_rel_m is None else "m AMSL"}})
    for t in threats:
        props = {"name": t.name, "range_m": t.range_m}
        feats.append({"type": "Feature", "geometry": {"type": "Point", "coordinates": [t.lon, t.lat]},
                      "properties": {**props, "kind": "threat"}})
        feats.append({"type": "Feature", "geometry": {"type": "Polygon", "coordinates": [[list(c) for c in t.ring]]},
                      "properties": {**props, "kind": "threat-range"}})
    return json.dumps({"type": "FeatureCollection", "features": feats}, indent=1, allow_nan=False) + "\n"


def _sub(parent: ET.Element, tag: str, text: str | None = None) -> ET.Element:
    e = ET.SubElement(parent, f"{{{KML_NS}}}{tag}")
    if text is not None:
        e.text = text
    return e


def _style(doc: ET.Element, sid: str, line: str, width: str, poly: str | None) -> None:
    st = _sub(doc, "Style")
    st.set("id", sid)
    ls = _sub(st, "LineStyle")
    _sub(ls, "color", line)
    _sub(ls, "width", width)
    if poly is not None:
        _sub(_sub(st, "PolyStyle"), "color", poly)


def to_kml(paths: Sequence[GeoPath], threats: Sequence[GeoThreat] = (), name: str = "uavtraj plan") -> str:
    """A KML 2.2 Document: a LineString Placemark per path, a Polygon Placemark per threat range."""
    ET.register_namespace("", KML_NS)
    root = ET.Element(f"{{{KML_NS}}}kml")
    doc = _sub(root, "Document")
    _sub(doc, "name", name)
    _style(doc, "path", "ffff00ff", "3", None)
    _style(doc, "threat", "ff0000ff", "2", "400000ff")
    for p in paths:
        pm = _sub(doc, "Placemark")
        _sub(pm, "name", p.name)
        _sub(pm, "description", f"{len(p.lat)} waypoints")
        _sub(pm, "styleUrl", "#path")
        ls = _sub(pm, "LineString")
        amsl = p.alt_amsl_m
        _sub(ls, "tessellate", "1")
        _sub(ls, "altitudeMode", "clampToGround" if amsl is None else "absolute")
        alts = [0.0] * len(p.lat) if amsl is None else amsl
        _sub(ls, "coordinates", " ".join(f"{lo:.10f},{la:.10f},{al:.3f}" for la, lo, al in zip(p.lat, p.lon, alts)))
    for t in threats:
        pm = _sub(doc, "Placemark")
        _sub(pm, "name", t.name)
        _sub(pm, "description", f"threat range {t.range_m:.1f} m")
        _sub(pm, "styleUrl", "#threat")
        poly = _sub(pm, "Polygon")
        _sub(poly, "tessellate", "1")
        _sub(poly, "altitudeMode", "clampToGround")
        ring = _sub(_sub(poly, "outerBoundaryIs"), "LinearRing")
        _sub(ring, "coordinates", " ".join(f"{lo:.10f},{la:.10f},0" for lo, la in t.ring))
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"
