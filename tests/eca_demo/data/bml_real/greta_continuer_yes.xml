<?xml version="1.0" encoding="ISO-8859-1" ?>
<fml-apml>
	<bml>
		<speech id="s1" start="0.0" language="english" voice="marytts" type="SAPI4" text="">
			<description level="1" type="gretabml">
				<reference>tmp/from-fml-apml.pho</reference>
			</description>
			<tm id="tm1"/>
				yes
			<tm id="tm2"/>
			<boundary id="b1" type="LL" start="s1:tm1" end="s1:tm2"/>
		</speech>
	</bml>
	<fml>
	</fml>
</fml-apml>
