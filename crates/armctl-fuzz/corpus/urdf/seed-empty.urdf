<robot name="empty"><link name="only"/></robot>
