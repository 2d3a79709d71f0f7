# controllers: added by the controller work (issue 3)
