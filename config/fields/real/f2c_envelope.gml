<?xml version="1.0" encoding="UTF-8"?>
<!-- The "boundary" Field polygon of Fields2Cover data/Envelope.xml, coordinates unchanged, wrapped in a GML 2 feature collection -->
<gml:FeatureCollection xmlns:gml="http://www.opengis.net/gml" xmlns:f2c="http://fields2cover.github.io/parcel">
<gml:featureMember>
<f2c:Field>
<f2c:geometry>
<gml:Polygon srsName="EPSG:4258">
<gml:outerBoundaryIs>
<gml:LinearRing>
<gml:coordinates>4.261999903178513,51.785970497504699 4.262038589314281,51.786039202423197 4.262347282962439,51.786768209806375 4.262830090865386,51.78787984623051 4.263215324719226,51.788780988539685 4.263449442390776,51.789348181795773 4.256016345252335,51.790638724388899 4.256037421483011,51.790578636884391 4.256620830470679,51.788990944908264 4.257326811374215,51.787053650535569 4.257493994205981,51.786601740034598 4.261951055826343,51.785827833304417 4.261999903178513,51.785970497504699</gml:coordinates>
</gml:LinearRing>
</gml:outerBoundaryIs>
</gml:Polygon>
</f2c:geometry>
</f2c:Field>
</gml:featureMember>
</gml:FeatureCollection>
