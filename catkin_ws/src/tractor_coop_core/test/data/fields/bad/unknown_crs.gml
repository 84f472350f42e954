<?xml version="1.0" encoding="UTF-8"?>
<!-- 200 m x 80 m in an unknown CRS, a 2 m x 2 m power-line pole footing in the middle -->
<gml:FeatureCollection xmlns:gml="http://www.opengis.net/gml" xmlns:tc="http://tractor_coop/field">
<gml:featureMember>
<tc:Field>
<tc:geometry>
<gml:Polygon srsName="EPSG:999999">
<gml:outerBoundaryIs><gml:LinearRing><gml:coordinates>0,0 200,0 200,80 0,80 0,0</gml:coordinates></gml:LinearRing></gml:outerBoundaryIs>
<gml:innerBoundaryIs><gml:LinearRing><gml:coordinates>99,39 99,41 101,41 101,39 99,39</gml:coordinates></gml:LinearRing></gml:innerBoundaryIs>
</gml:Polygon>
</tc:geometry>
</tc:Field>
</gml:featureMember>
</gml:FeatureCollection>
