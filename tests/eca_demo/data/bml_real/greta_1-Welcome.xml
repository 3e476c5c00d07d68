<?xml version="1.0" encoding="ISO-8859-1" ?>
<fml-apml>
	<bml>
		<speech id="s1" start="0.0" language="english" voice="marytts" type="SAPI4" text="">
			<description level="1" type="gretabml">
				<reference>tmp/from-fml-apml.pho</reference>
			</description>
				
			<tm id="tm1"/>
				Hello,
			<tm id="tm2"/>
				My name is Camille.
			<tm id="tm3"/>	
				I am one of the virtual character
			<tm id="tm4"/>
				 of the Greta platform.
			<tm id="tm5"/>	
				
			
			<pitchaccent id="pa2" type="HStar" level="medium" start="s1:tm3" end="s1:tm4" importance="1"/>
			<boundary type="LL" id="b1" start="s1:tm5" end="s1:tm5+0.5"/>
		</speech>
	</bml>
	<fml>
		<deictic id="d1" type="selftouch" start="s1:tm2" end="s1:tm3" importance="1.0"/> <!-- target="Andre_chair0" -->
		<performative id="p1" type="greet" start="s1:tm1" end="s1:tm2" importance="1.0"/>
		<emotion id="e1" type="joyStrong" start="s1:tm2" end="s1:tm3" importance="1.0"/>
		<performative id="p2" type="propose" start="s1:tm3" end="s1:tm5" importance="1.0"/>
	</fml>
</fml-apml>
