<?xml version="1.0" encoding="utf-8" ?>
<act>
	<bml>
		<gaze target="camera">
			<sbm:chest/><!-- default zeroes -->
			<sbm:neck pitch="60" /><!-- downward to jut forward -->
			<sbm:head/><!-- default zeroes, trying to realign -->
			
			<!-- the above is the same as...
			<sbm:neck pitch="60" interpolate-bias="false" />
			-->
		</gaze>
	</bml>
</act>
